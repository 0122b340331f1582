#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// First
    #[var(input)]
    pub a: f64,
    /// Pinned past the end of the table
    #[var(output, vr = 5)]
    pub b: f64,
}
fn main() {}
