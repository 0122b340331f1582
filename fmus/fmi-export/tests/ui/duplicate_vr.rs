#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// First
    #[var(input, vr = 1)]
    pub a: f64,
    /// Second, pinned to the same value reference
    #[var(output, vr = 1)]
    pub b: f64,
}
fn main() {}
