#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// A float of the wrong width
    #[var(input)]
    pub u: f32,
}
fn main() {}
