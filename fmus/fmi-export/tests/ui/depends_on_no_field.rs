#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// An input
    #[var(input)]
    pub u: f64,
    /// An output depending on a misspelt input
    #[var(output, depends_on = [u, v])]
    pub y: f64,
}
fn main() {}
