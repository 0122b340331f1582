#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// No causality given
    #[var(unit = "m")]
    pub x: f64,
}
fn main() {}
