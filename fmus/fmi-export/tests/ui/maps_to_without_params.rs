#[derive(fmi_export::FmuVariables)]
pub struct M {
    /// A parameter mapped to a physics field, but no `#[fmu(params = ..)]`
    #[var(parameter, maps_to = motor.resistance)]
    pub resistance: f64,
}
fn main() {}
