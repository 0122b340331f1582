#[derive(Default)]
pub struct Params {
    pub resistance: f64,
}

#[derive(fmi_export::FmuVariables)]
#[fmu(params = Params)]
pub struct M {
    /// A mapped parameter takes its start from `Params::default()`, not from `start`
    #[var(parameter, start = 2.0, maps_to = resistance)]
    pub resistance: f64,
}
fn main() {}
