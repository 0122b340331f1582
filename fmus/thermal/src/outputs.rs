//! The outputs copied from the model's state after initialisation and every step.

use crate::Thermal;

impl Thermal {
    pub(crate) fn publish(&mut self) {
        let model = self.model();
        let inp = self.effective_inputs();
        let s = self.state.as_ref().expect("initialised");
        let o = model.outputs(&inp, s);
        self.gas_temperature = o.t_gas;
        self.ballonet_temperature = o.t_ballonet;
        self.gas_pressure = o.pressure;
        self.superpressure = o.superpressure;
        self.ballonet_volume = o.ballonet_volume;
        self.ballonet_air_mass = o.ballonet_mass;
        self.valve_mass_flow = o.valve_flow;
        self.net_buoyancy = o.net_buoyancy;
        self.envelope_temperature_min = o.env_min;
        self.envelope_temperature_mean = o.env_mean;
        self.envelope_temperature_max = o.env_max;
        self.cell_temperature_min = o.cell_min;
        self.cell_temperature_mean = o.cell_mean;
        self.cell_temperature_max = o.cell_max;
        self.electrical_power = o.power;
        self.stress_resultant = o.stress;
        self.stress_margin = self.material_strength / self.safety_factor - o.stress;
        self.energy_residual = s.ledger.residual();
        self.energy_residual_relative = s.ledger.relative_residual();
        self.absorbed_energy = s.ledger.absorbed;
    }
}
