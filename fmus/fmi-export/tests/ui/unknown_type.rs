#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// A quantity of no known type
    #[var(input, ty = Luminosity)]
    pub brightness: f64,
}
fn main() {}
