#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// A length in an unknown unit
    #[var(parameter, unit = "furlong")]
    pub length: f64,
}
fn main() {}
