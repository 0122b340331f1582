//! `Controller` FMU: the elevation law of thesis 4.7.3 (gain 1630 V/rad on the angle error,
//! command saturated at 48 V), the pointing geometry of 4.4 (Sun and tether vectors in, demands
//! computed on the 1.81° tolerance of 4.5.1) and the full-state-feedback azimuth law of 4.8.1
//! (`τ = −K x`, x = [azimuth error, aerostat rate], saturated at 71.5 kN m). Variables added after
//! the first (elevation-only) version are appended, so the first nine value references stay.
#![allow(non_snake_case)]

use control::azimuth::{lqr_double_integrator, AzimuthLaw, K_UNCONSTRAINED, TORQUE_LIMIT};
use control::elevation::ElevationLaw;
use control::geometry::{body_view, sun_vector, tether_vector, wrap_pi, Actuation, LocalAxes};
use control::tracking::{tracking_demand, AEROSTAT_INERTIA, TRACKING_TOLERANCE};
use drives::allocation::{allocate, AllocationParams};
use drives::{FanParams, WheelParams};
use fmi_export::{FmuEnum, FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "Controller",
    description = "Pointing controller of the solar aerostat: elevation law (4.7.3), pointing geometry (4.4) and azimuth LQR law (4.8.1) of Greenhalgh (2017)",
    default_experiment(start = 0.0, stop = 10.0, step = 0.01),
    params = ElevationLaw,
    dependency_set(ALL_INPUTS = [elevation_demand, elevation_measured, sun_azimuth, sun_elevation, tether_vector_x, tether_vector_y, tether_vector_z, azimuth_measured, azimuth_demand_input]),
    dependency_set(TORQUE_INPUTS = [elevation_demand, elevation_measured, sun_azimuth, sun_elevation, tether_vector_x, tether_vector_y, tether_vector_z, azimuth_measured, azimuth_rate_measured, azimuth_demand_input]),
    dependency_set(VIEW_INPUTS = [elevation_measured, sun_azimuth, sun_elevation, tether_vector_x, tether_vector_y, tether_vector_z, azimuth_measured]),
    dependency_set(TETHER_INPUTS = [tether_vector_x, tether_vector_y, tether_vector_z]),
    dependency_set(ALLOC_INPUTS = [elevation_demand, elevation_measured, sun_azimuth, sun_elevation, tether_vector_x, tether_vector_y, tether_vector_z, azimuth_measured, azimuth_rate_measured, azimuth_demand_input, wheel_speed_measured, wheel_unloading_measured]),
)]
pub struct Controller {
    // parameters
    /// Gain K on the elevation angle error (Fig 4.16: 1630)
    #[var(tunable, unit = "V/rad", range = 0.0..=1e6, maps_to = gain)]
    pub elevation_gain: f64,
    /// Saturation of the elevation voltage command (4.7.3: 48 V)
    #[var(tunable, ty = Voltage, range = 0.0..=1000.0, maps_to = voltage_limit)]
    pub elevation_voltage_limit: f64,
    // inputs
    /// Demanded elevation angle theta_e (pointing_mode 0; start: the operating point's, physics_core::operating_point)
    #[var(input, ty = Angle, range = -10.0..=10.0, start = physics_core::operating_point::ELEVATION)]
    pub elevation_demand: f64,
    /// Measured elevation angle (from ElevationDrive.angle)
    #[var(input, ty = Angle, range = -1e3..=1e3, start = physics_core::operating_point::ELEVATION)]
    pub elevation_measured: f64,
    /// Measured elevation rate (from ElevationDrive.rate; unused by the proportional law)
    #[var(input, ty = AngularVelocity, range = -100.0..=100.0)]
    pub elevation_rate_measured: f64,
    // outputs
    /// Elevation motor voltage command sat(K (demand - measured))
    #[var(output, ty = Voltage, depends_on = [ALL_INPUTS])]
    pub elevation_voltage: f64,
    /// Elevation error demand - measured
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub elevation_error: f64,
    /// Elevation error in degrees (as plotted in Fig 4.18)
    #[var(output, unit = "deg", depends_on = [ALL_INPUTS])]
    pub elevation_error_deg: f64,
    /// True while the voltage command is saturated
    #[var(output, discrete, depends_on = [ALL_INPUTS])]
    pub elevation_saturated: bool,
    // ---- appended (pointing geometry and azimuth law)
    // parameters
    /// 0: demands from the inputs elevation_demand, azimuth_demand_input; 1: Sun tracking, demands from the geometry (4.4) on the tracking tolerance (4.5.1)
    #[var(parameter, enumeration = PointingMode, start = PointingMode::SunTracking)]
    pub pointing_mode: i32,
    /// Pointing tolerance of the azimuth demand near the tether axis (4.5.1: 1.81 deg); 0 = exact demand
    #[var(tunable, ty = Angle, range = 0.0..=0.5, start = TRACKING_TOLERANCE)]
    pub tracking_tolerance: f64,
    /// Azimuth gain K0 on the azimuth error, N.m/rad (4.8.1: 13.75e6; constrained design 13e6)
    #[var(tunable, range = 0.0..=1e12, start = K_UNCONSTRAINED[0])]
    pub azimuth_K0: f64,
    /// Azimuth gain K1 on the aerostat rate (4.8.1: 75.5e6; constrained design 306e6)
    #[var(tunable, unit = "N.m.s/rad", range = 0.0..=1e13, start = K_UNCONSTRAINED[1])]
    pub azimuth_K1: f64,
    /// Saturate the azimuth torque demand at torque_limit
    #[var(tunable, start = true)]
    pub torque_saturation: bool,
    /// Azimuth torque saturation (4.8.1: 71.5 kN m = 2200 N at 32.5 m)
    #[var(tunable, ty = Torque, range = 0.0..=1e12, start = TORQUE_LIMIT)]
    pub torque_limit: f64,
    /// Use the tether_vector inputs (from Tether); false: fixed_tether_inclination/azimuth
    #[var(parameter, start = true)]
    pub use_tether_input: bool,
    /// Inclination of the uppermost tether segment from the vertical when use_tether_input = false (limit condition 27.47 deg, mean wind 15.25 deg)
    #[var(parameter, ty = Angle, range = 0.0..=std::f64::consts::FRAC_PI_2)]
    pub fixed_tether_inclination: f64,
    /// Compass direction (clockwise from North) the fixed tether leans towards, i.e. of the aerostat from the anchor (pi = South)
    #[var(parameter, ty = Angle, range = -10.0..=10.0, start = std::f64::consts::PI)]
    pub fixed_tether_azimuth: f64,
    /// Geodetic latitude: the celestial pole about which the Sun's daily path turns, used by the tracking demand near the tether axis
    #[var(parameter, ty = Angle, range = -std::f64::consts::FRAC_PI_2..=std::f64::consts::FRAC_PI_2, start = 50.93f64.to_radians())]
    pub site_latitude: f64,
    /// Sun tracking starts when the solar elevation reaches this (default: upper limb on the 6 km horizon, -2.752 deg); below it the azimuth is held and the elevation parked
    #[var(tunable, ty = Angle, range = -1.6..=1.6, start = control::tracking::sun_visibility_elevation(6000.0))]
    pub sun_min_elevation: f64,
    /// Elevation demand while the Sun is below sun_min_elevation
    #[var(tunable, ty = Angle, range = -10.0..=10.0)]
    pub park_elevation: f64,
    // inputs
    /// Solar azimuth, clockwise from North (from Atmosphere.sun_azimuth)
    #[var(input, ty = Angle, range = -10.0..=10.0, start = physics_core::operating_point::SUN_AZIMUTH)]
    pub sun_azimuth: f64,
    /// Solar elevation (from Atmosphere.sun_elevation)
    #[var(input, ty = Angle, range = -1.6..=1.6, start = physics_core::operating_point::SUN_ELEVATION)]
    pub sun_elevation: f64,
    /// Unit vector of the uppermost tether segment, pointing up, global x (North) (from Tether)
    #[var(input, unit = "1", range = -1.5..=1.5, start = physics_core::operating_point::TETHER_VECTOR[0])]
    pub tether_vector_x: f64,
    /// Tether unit vector, global y (West)
    #[var(input, unit = "1", range = -1.5..=1.5, start = physics_core::operating_point::TETHER_VECTOR[1])]
    pub tether_vector_y: f64,
    /// Tether unit vector, global z (up)
    #[var(input, unit = "1", range = -1.5..=1.5, start = physics_core::operating_point::TETHER_VECTOR[2])]
    pub tether_vector_z: f64,
    /// Measured azimuth actuation theta_a, right-handed about the tether (from AzimuthDrive.azimuth; any number of turns)
    #[var(input, ty = Angle, start = physics_core::operating_point::AZIMUTH)]
    pub azimuth_measured: f64,
    /// Measured azimuth rate (from AzimuthDrive.azimuth_rate)
    #[var(input, ty = AngularVelocity, range = -100.0..=100.0)]
    pub azimuth_rate_measured: f64,
    /// Measured reaction-wheel speed (from AzimuthDrive.wheel_speed; informational)
    #[var(input, ty = AngularVelocity, range = -1e4..=1e4)]
    pub wheel_speed_measured: f64,
    /// Demanded azimuth actuation in pointing_mode 0 (start: the operating point's)
    #[var(input, ty = Angle, start = physics_core::operating_point::AZIMUTH)]
    pub azimuth_demand_input: f64,
    // outputs
    /// Azimuth demand theta_a,d used by the law (unwrapped within pi of azimuth_measured in Sun tracking)
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub azimuth_demand: f64,
    /// Elevation demand used by the elevation law (input in mode 0, geometry in mode 1)
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub elevation_demand_used: f64,
    /// Azimuth error theta_a - theta_a,d wrapped to (-pi, pi] (first state of x)
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub azimuth_error: f64,
    /// Azimuth error in degrees (Figs 4.22-4.23)
    #[var(output, unit = "deg", depends_on = [ALL_INPUTS])]
    pub azimuth_error_deg: f64,
    /// Azimuth torque demand sat(-K x), x = [azimuth_error, azimuth_rate_measured] (to AzimuthDrive.torque_demand)
    #[var(output, ty = Torque, depends_on = [TORQUE_INPUTS])]
    pub azimuth_torque_demand: f64,
    /// True while the torque demand is saturated
    #[var(output, discrete, depends_on = [TORQUE_INPUTS])]
    pub azimuth_torque_saturated: bool,
    /// Array axis p from the measured actuation angles (eqs 4.10-4.11), global x
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS], start = 1.0)]
    pub pointing_vector_x: f64,
    /// Array axis p, global y
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub pointing_vector_y: f64,
    /// Array axis p, global z
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub pointing_vector_z: f64,
    /// Angle between p and the Sun vector s (= beta_s)
    #[var(output, ty = Angle, depends_on = [VIEW_INPUTS])]
    pub pointing_error: f64,
    /// Pointing error in degrees
    #[var(output, unit = "deg", depends_on = [VIEW_INPUTS])]
    pub pointing_error_deg: f64,
    /// Sun unit vector in the body frame (x_b = e x p, y_b = e, z_b = p), x
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub sun_body_x: f64,
    /// Sun unit vector in the body frame, y
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub sun_body_y: f64,
    /// Sun unit vector in the body frame, z (array axis) = cos beta_s
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS], start = 1.0)]
    pub sun_body_z: f64,
    /// Downward vertical in the body frame, x
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub ground_body_x: f64,
    /// Downward vertical in the body frame, y
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub ground_body_y: f64,
    /// Downward vertical in the body frame, z = cos beta_g
    #[var(output, unit = "1", depends_on = [VIEW_INPUTS])]
    pub ground_body_z: f64,
    /// Pointing error beta_s between the array axis and the Sun (to SolarArray.pointing_error)
    #[var(output, ty = Angle, depends_on = [VIEW_INPUTS])]
    pub beta_s: f64,
    /// Angle beta_g between the array axis and the downward vertical (to SolarArray.ground_angle)
    #[var(output, ty = Angle, depends_on = [VIEW_INPUTS], start = std::f64::consts::FRAC_PI_2)]
    pub beta_g: f64,
    /// True in Sun tracking while the Sun is above sun_min_elevation
    #[var(output, discrete, depends_on = [sun_elevation])]
    pub tracking_active: bool,
    /// Exact solution of p = s for the azimuth (no tolerance; for comparison)
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub exact_azimuth_demand: f64,
    /// Exact solution of p = s for the elevation
    #[var(output, ty = Angle, depends_on = [ALL_INPUTS])]
    pub exact_elevation_demand: f64,
    /// Inclination of the tether vector used, from the vertical
    #[var(output, ty = Angle, depends_on = [TETHER_INPUTS])]
    pub tether_inclination: f64,
    // Fig 4.36 allocation of the torque demand (appended; AzimuthDrive applies the same function)
    /// Fig 4.36: demands below this go to the reaction wheel alone (110 N m)
    #[var(tunable, ty = Torque, range = 0.0..=1e4, start = AllocationParams::default().wheel_only_below)]
    pub wheel_only_below: f64,
    /// Fig 4.36: demands above this go to the fans alone (220 N m); linear blend between
    #[var(tunable, ty = Torque, range = 0.0..=1e5, start = AllocationParams::default().fans_only_above)]
    pub fans_only_above: f64,
    /// AzimuthDrive.wheel_unloading: while true the fans take the whole demand (4.8.4)
    #[var(input, discrete)]
    pub wheel_unloading_measured: bool,
    /// Share of the azimuth torque demand given to the reaction wheel (Fig 4.36)
    #[var(output, ty = Torque, depends_on = [ALLOC_INPUTS])]
    pub wheel_torque_command: f64,
    /// Share of the azimuth torque demand given to the fans (Fig 4.36)
    #[var(output, ty = Torque, depends_on = [ALLOC_INPUTS])]
    pub fan_torque_command: f64,
    /// Reaction-wheel motor voltage for its share at the measured wheel speed (Table 4.6 motor)
    #[var(output, ty = Voltage, depends_on = [ALLOC_INPUTS])]
    pub wheel_voltage_command: f64,
    /// Propeller speed set-point of fan 1 (thrust in +azimuth)
    #[var(output, ty = AngularVelocity, depends_on = [ALLOC_INPUTS])]
    pub fan1_speed_setpoint: f64,
    /// Propeller speed set-point of fan 2 (thrust in -azimuth)
    #[var(output, ty = AngularVelocity, depends_on = [ALLOC_INPUTS])]
    pub fan2_speed_setpoint: f64,
    // LQR design of the azimuth gains (4.8.1, appended): a search over the weights (Q0, Q1, R)
    // runs the FMU with the gain they give, from the same closed form as `tools/control-design`.
    /// At initialisation set azimuth_K0, azimuth_K1 to the LQR gain of J θ̈ = τ for the weights below (4.8.1)
    #[var(parameter, start = false)]
    pub azimuth_gains_from_lqr: bool,
    /// LQR weight on the squared azimuth error (4.8.1 initial guess 1e5)
    #[var(parameter, range = 0.0..=1e30, start = 1e5)]
    pub azimuth_lqr_Q0: f64,
    /// LQR weight on the squared azimuth rate (4.8.1 initial guess 1e7)
    #[var(parameter, range = 0.0..=1e30, start = 1e7)]
    pub azimuth_lqr_Q1: f64,
    /// LQR weight on the squared torque (4.8.1 initial guess 1e-9)
    #[var(parameter, range = 0.0..=1e30, start = 1e-9)]
    pub azimuth_lqr_R: f64,
    /// Moment of inertia J of the design model J θ̈ = τ (4.5.1: 3.21e7 kg m²)
    #[var(parameter, unit = "kg.m2", range = 0.0..=1e12, start = AEROSTAT_INERTIA)]
    pub azimuth_lqr_inertia: f64,
}

/// How the demands are made: the values of the `pointing_mode` parameter (an FMI Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
#[repr(i32)]
pub enum PointingMode {
    /// Demands from the inputs `elevation_demand`, `azimuth_demand_input`.
    Manual = 0,
    /// Sun tracking: demands from the geometry (4.4) on the tracking tolerance (4.5.1).
    SunTracking = 1,
}

/// `pointing_mode` values ([`PointingMode`] as integers).
pub const MODE_MANUAL: i32 = PointingMode::Manual as i32;
pub const MODE_SUN_TRACKING: i32 = PointingMode::SunTracking as i32;

impl Controller {
    /// Tether unit vector: the input (normalised) or the fixed inclination.
    fn tether(&self) -> [f64; 3] {
        let v = [self.tether_vector_x, self.tether_vector_y, self.tether_vector_z];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if self.use_tether_input && n > 1e-9 && n.is_finite() {
            [v[0] / n, v[1] / n, v[2] / n]
        } else {
            tether_vector(self.fixed_tether_inclination, self.fixed_tether_azimuth)
        }
    }

    fn evaluate(&mut self) {
        let measured = Actuation { azimuth: self.azimuth_measured, elevation: self.elevation_measured };
        let a = self.tether();
        let axes = LocalAxes::from_tether(a);
        self.tether_inclination = a[2].clamp(-1.0, 1.0).acos();
        let s = sun_vector(self.sun_azimuth, self.sun_elevation);

        // Demands.
        let tracking = self.pointing_mode == MODE_SUN_TRACKING;
        let (az_demand, el_demand) = if tracking {
            let d = tracking_demand(&axes, s, self.site_latitude, self.tracking_tolerance, measured);
            self.exact_azimuth_demand = d.exact.azimuth;
            self.exact_elevation_demand = d.exact.elevation;
            self.tracking_active = self.sun_elevation >= self.sun_min_elevation;
            if self.tracking_active {
                (d.demand.azimuth, d.demand.elevation)
            } else {
                // Sun below the threshold: hold the azimuth (rate damping only), park the elevation.
                (self.azimuth_measured, self.park_elevation)
            }
        } else {
            self.tracking_active = false;
            self.exact_azimuth_demand = self.azimuth_demand_input;
            self.exact_elevation_demand = self.elevation_demand;
            (self.azimuth_demand_input, self.elevation_demand)
        };
        self.azimuth_demand = az_demand;
        self.elevation_demand_used = el_demand;

        // Elevation law (4.7.3). In manual mode exactly as the first version; in Sun tracking the
        // error is wrapped to (−π, π] (the elevation axis turns through 360°, 2.3).
        let law = self.mapped_params();
        self.elevation_error =
            if tracking { wrap_pi(el_demand - self.elevation_measured) } else { el_demand - self.elevation_measured };
        self.elevation_error_deg = self.elevation_error.to_degrees();
        let target = self.elevation_measured + self.elevation_error;
        self.elevation_voltage = law.voltage(target, self.elevation_measured);
        self.elevation_saturated = law.saturated(target, self.elevation_measured);

        // Azimuth law (4.8.1): x = [θ − θ_d (shortest way), ω].
        self.azimuth_error = wrap_pi(self.azimuth_measured - az_demand);
        self.azimuth_error_deg = self.azimuth_error.to_degrees();
        let az_law = AzimuthLaw {
            k0: self.azimuth_K0,
            k1: self.azimuth_K1,
            torque_limit: if self.torque_saturation { Some(self.torque_limit) } else { None },
        };
        self.azimuth_torque_demand = az_law.torque(self.azimuth_error, self.azimuth_rate_measured);
        self.azimuth_torque_saturated = self.torque_saturation
            && az_law.raw_torque(self.azimuth_error, self.azimuth_rate_measured).abs() > self.torque_limit;

        // Actuator commands after the Fig 4.36 allocation, for the wheel speed measured.
        let alloc = AllocationParams { wheel_only_below: self.wheel_only_below, fans_only_above: self.fans_only_above };
        let cmd = allocate(
            self.azimuth_torque_demand,
            self.wheel_speed_measured,
            self.wheel_unloading_measured,
            &alloc,
            &WheelParams::default(),
            &FanParams::default(),
        );
        self.wheel_torque_command = cmd.wheel_torque;
        self.fan_torque_command = cmd.fan_torque;
        self.wheel_voltage_command = cmd.wheel_voltage;
        self.fan1_speed_setpoint = cmd.fan1_setpoint;
        self.fan2_speed_setpoint = cmd.fan2_setpoint;

        // Measured pointing, body-frame directions.
        let bv = body_view(&axes, measured, s);
        [self.pointing_vector_x, self.pointing_vector_y, self.pointing_vector_z] = bv.pointing;
        [self.sun_body_x, self.sun_body_y, self.sun_body_z] = bv.sun_body;
        [self.ground_body_x, self.ground_body_y, self.ground_body_z] = bv.ground_body;
        self.pointing_error = bv.beta_s;
        self.pointing_error_deg = bv.beta_s.to_degrees();
        self.beta_s = bv.beta_s;
        self.beta_g = bv.beta_g;
    }
}

impl FmuModel for Controller {
    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        if self.azimuth_gains_from_lqr {
            let (q0, q1, r, j) =
                (self.azimuth_lqr_Q0, self.azimuth_lqr_Q1, self.azimuth_lqr_R, self.azimuth_lqr_inertia);
            let [k0, k1] = lqr_double_integrator(j, q0, q1, r).ok_or_else(|| {
                ModelError::Error(format!(
                    "azimuth_gains_from_lqr: no LQR gain for azimuth_lqr_Q0 = {q0:e}, azimuth_lqr_Q1 = {q1:e}, \
                     azimuth_lqr_R = {r:e}, azimuth_lqr_inertia = {j:e} (needs Q0 > 0, Q1 >= 0, R > 0, J > 0)"
                ))
            })?;
            self.azimuth_K0 = k0;
            self.azimuth_K1 = k1;
        }
        self.evaluate();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.evaluate();
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        // Algebraic law: outputs follow the inputs held over the step.
        self.evaluate();
        Ok(())
    }
}

fmi_export::export_fmu!(Controller);
