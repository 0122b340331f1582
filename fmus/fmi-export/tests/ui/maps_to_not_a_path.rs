#[derive(Default)]
pub struct Params {
    pub resistance: f64,
}

#[derive(fmi_export::FmuVariables)]
#[fmu(params = Params)]
pub struct M {
    /// `maps_to` names a field of `Params`, not an expression
    #[var(parameter, maps_to = resistance * 2.0)]
    pub resistance: f64,
}
fn main() {}
