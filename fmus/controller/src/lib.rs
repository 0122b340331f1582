//! `Controller` FMU: the elevation law of thesis 4.7.3 (gain 1630 V/rad on the angle error,
//! command saturated at 48 V), the pointing geometry of 4.4 (Sun and tether vectors in, demands
//! computed on the 1.81° tolerance of 4.5.1) and the full-state-feedback azimuth law of 4.8.1
//! (`τ = −K x`, x = [azimuth error, aerostat rate], saturated at 71.5 kN m). Variables added after
//! the first (elevation-only) version are appended, so the first nine value references stay.
#![allow(non_snake_case)]

use control::azimuth::{AzimuthLaw, K_UNCONSTRAINED, TORQUE_LIMIT};
use control::elevation::ElevationLaw;
use control::geometry::{body_view, sun_vector, tether_vector, wrap_pi, Actuation, LocalAxes};
use control::tracking::{tracking_demand, TRACKING_TOLERANCE};
use drives::allocation::{allocate, AllocationParams};
use drives::{FanParams, WheelParams};
use fmi_export::model_description::DefaultExperiment;
use fmi_export::{FmuModel, Log, ModelError, Var};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controller {
    // parameters
    pub elevation_gain: f64,
    pub elevation_voltage_limit: f64,
    // inputs
    pub elevation_demand: f64,
    pub elevation_measured: f64,
    pub elevation_rate_measured: f64,
    // outputs
    pub elevation_voltage: f64,
    pub elevation_error: f64,
    pub elevation_error_deg: f64,
    pub elevation_saturated: bool,
    // ---- appended (pointing geometry and azimuth law)
    // parameters
    pub pointing_mode: i32,
    pub tracking_tolerance: f64,
    pub azimuth_K0: f64,
    pub azimuth_K1: f64,
    pub torque_saturation: bool,
    pub torque_limit: f64,
    pub use_tether_input: bool,
    pub fixed_tether_inclination: f64,
    pub fixed_tether_azimuth: f64,
    pub site_latitude: f64,
    pub sun_min_elevation: f64,
    pub park_elevation: f64,
    // inputs
    pub sun_azimuth: f64,
    pub sun_elevation: f64,
    pub tether_vector_x: f64,
    pub tether_vector_y: f64,
    pub tether_vector_z: f64,
    pub azimuth_measured: f64,
    pub azimuth_rate_measured: f64,
    pub wheel_speed_measured: f64,
    pub azimuth_demand_input: f64,
    // outputs
    pub azimuth_demand: f64,
    pub elevation_demand_used: f64,
    pub azimuth_error: f64,
    pub azimuth_error_deg: f64,
    pub azimuth_torque_demand: f64,
    pub azimuth_torque_saturated: bool,
    pub pointing_vector_x: f64,
    pub pointing_vector_y: f64,
    pub pointing_vector_z: f64,
    pub pointing_error: f64,
    pub pointing_error_deg: f64,
    pub sun_body_x: f64,
    pub sun_body_y: f64,
    pub sun_body_z: f64,
    pub ground_body_x: f64,
    pub ground_body_y: f64,
    pub ground_body_z: f64,
    pub beta_s: f64,
    pub beta_g: f64,
    pub tracking_active: bool,
    pub exact_azimuth_demand: f64,
    pub exact_elevation_demand: f64,
    pub tether_inclination: f64,
    // Fig 4.36 allocation of the torque demand (appended; AzimuthDrive applies the same function)
    pub wheel_only_below: f64,
    pub fans_only_above: f64,
    pub wheel_unloading_measured: bool,
    pub wheel_torque_command: f64,
    pub fan_torque_command: f64,
    pub wheel_voltage_command: f64,
    pub fan1_speed_setpoint: f64,
    pub fan2_speed_setpoint: f64,
}

/// `pointing_mode` values.
pub const MODE_MANUAL: i32 = 0;
pub const MODE_SUN_TRACKING: i32 = 1;

impl Default for Controller {
    fn default() -> Self {
        let law = ElevationLaw::default();
        Controller {
            elevation_gain: law.gain,
            elevation_voltage_limit: law.voltage_limit,
            elevation_demand: 0.0,
            elevation_measured: 0.0,
            elevation_rate_measured: 0.0,
            elevation_voltage: 0.0,
            elevation_error: 0.0,
            elevation_error_deg: 0.0,
            elevation_saturated: false,
            pointing_mode: MODE_MANUAL,
            tracking_tolerance: TRACKING_TOLERANCE,
            azimuth_K0: K_UNCONSTRAINED[0],
            azimuth_K1: K_UNCONSTRAINED[1],
            torque_saturation: true,
            torque_limit: TORQUE_LIMIT,
            use_tether_input: true,
            fixed_tether_inclination: 0.0,
            fixed_tether_azimuth: std::f64::consts::PI,
            site_latitude: 50.93f64.to_radians(),
            // Upper limb on the 6 km horizon (the Atmosphere's sun_visible_fraction > 0).
            sun_min_elevation: control::tracking::sun_visibility_elevation(6000.0),
            park_elevation: 0.0,
            sun_azimuth: std::f64::consts::PI,
            sun_elevation: 0.0,
            tether_vector_x: 0.0,
            tether_vector_y: 0.0,
            tether_vector_z: 1.0,
            azimuth_measured: 0.0,
            azimuth_rate_measured: 0.0,
            wheel_speed_measured: 0.0,
            azimuth_demand_input: 0.0,
            azimuth_demand: 0.0,
            elevation_demand_used: 0.0,
            azimuth_error: 0.0,
            azimuth_error_deg: 0.0,
            azimuth_torque_demand: 0.0,
            azimuth_torque_saturated: false,
            pointing_vector_x: 1.0,
            pointing_vector_y: 0.0,
            pointing_vector_z: 0.0,
            pointing_error: 0.0,
            pointing_error_deg: 0.0,
            sun_body_x: 0.0,
            sun_body_y: 0.0,
            sun_body_z: 1.0,
            ground_body_x: 0.0,
            ground_body_y: 0.0,
            ground_body_z: 0.0,
            beta_s: 0.0,
            beta_g: std::f64::consts::FRAC_PI_2,
            tracking_active: false,
            exact_azimuth_demand: 0.0,
            exact_elevation_demand: 0.0,
            tether_inclination: 0.0,
            wheel_only_below: AllocationParams::default().wheel_only_below,
            fans_only_above: AllocationParams::default().fans_only_above,
            wheel_unloading_measured: false,
            wheel_torque_command: 0.0,
            fan_torque_command: 0.0,
            wheel_voltage_command: 0.0,
            fan1_speed_setpoint: 0.0,
            fan2_speed_setpoint: 0.0,
        }
    }
}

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
        let law = ElevationLaw { gain: self.elevation_gain, voltage_limit: self.elevation_voltage_limit };
        self.elevation_error = if tracking {
            wrap_pi(el_demand - self.elevation_measured)
        } else {
            el_demand - self.elevation_measured
        };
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
        self.azimuth_torque_saturated =
            self.torque_saturation && az_law.raw_torque(self.azimuth_error, self.azimuth_rate_measured).abs() > self.torque_limit;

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
    const MODEL_IDENTIFIER: &'static str = "Controller";
    const DESCRIPTION: &'static str =
        "Pointing controller of the solar aerostat: elevation law (4.7.3), pointing geometry (4.4) and azimuth LQR law (4.8.1) of Greenhalgh (2017)";

    fn variables() -> Vec<Var<Self>> {
        const ALL_INPUTS: &[&str] = &[
            "elevation_demand", "elevation_measured", "sun_azimuth", "sun_elevation", "tether_vector_x",
            "tether_vector_y", "tether_vector_z", "azimuth_measured", "azimuth_demand_input",
        ];
        const EL_INPUTS: &[&str] = ALL_INPUTS;
        const ALLOC_INPUTS: &[&str] = &[
            "elevation_demand", "elevation_measured", "sun_azimuth", "sun_elevation", "tether_vector_x",
            "tether_vector_y", "tether_vector_z", "azimuth_measured", "azimuth_rate_measured", "azimuth_demand_input",
            "wheel_speed_measured", "wheel_unloading_measured",
        ];
        const TORQUE_INPUTS: &[&str] = &[
            "elevation_demand", "elevation_measured", "sun_azimuth", "sun_elevation", "tether_vector_x",
            "tether_vector_y", "tether_vector_z", "azimuth_measured", "azimuth_rate_measured", "azimuth_demand_input",
        ];
        const VIEW_INPUTS: &[&str] = &[
            "elevation_measured", "sun_azimuth", "sun_elevation", "tether_vector_x", "tether_vector_y",
            "tether_vector_z", "azimuth_measured",
        ];
        const TETHER_INPUTS: &[&str] = &["tether_vector_x", "tether_vector_y", "tether_vector_z"];
        vec![
            Var::<Self>::real("elevation_gain", |m| &mut m.elevation_gain).tunable().unit("V/rad").range(0.0, 1e6)
                .describe("Gain K on the elevation angle error (Fig 4.16: 1630)"),
            Var::<Self>::real("elevation_voltage_limit", |m| &mut m.elevation_voltage_limit).tunable().of_type("Voltage").range(0.0, 1000.0)
                .describe("Saturation of the elevation voltage command (4.7.3: 48 V)"),
            Var::<Self>::real("elevation_demand", |m| &mut m.elevation_demand).input().of_type("Angle").range(-10.0, 10.0)
                .describe("Demanded elevation angle theta_e"),
            Var::<Self>::real("elevation_measured", |m| &mut m.elevation_measured).input().of_type("Angle").range(-1e3, 1e3)
                .describe("Measured elevation angle (from ElevationDrive.angle)"),
            Var::<Self>::real("elevation_rate_measured", |m| &mut m.elevation_rate_measured).input().of_type("AngularVelocity").range(-100.0, 100.0)
                .describe("Measured elevation rate (from ElevationDrive.rate; unused by the proportional law)"),
            Var::<Self>::real("elevation_voltage", |m| &mut m.elevation_voltage).output().of_type("Voltage").depends_on(EL_INPUTS)
                .describe("Elevation motor voltage command sat(K (demand - measured))"),
            Var::<Self>::real("elevation_error", |m| &mut m.elevation_error).output().of_type("Angle").depends_on(EL_INPUTS)
                .describe("Elevation error demand - measured"),
            Var::<Self>::real("elevation_error_deg", |m| &mut m.elevation_error_deg).output().unit("deg").depends_on(EL_INPUTS)
                .describe("Elevation error in degrees (as plotted in Fig 4.18)"),
            Var::<Self>::boolean("elevation_saturated", |m| &mut m.elevation_saturated).output().discrete().depends_on(EL_INPUTS)
                .describe("True while the voltage command is saturated"),
            // ---- appended: pointing geometry and azimuth law
            Var::<Self>::integer("pointing_mode", |m| &mut m.pointing_mode).parameter().range(0.0, 1.0)
                .describe("0: demands from the inputs elevation_demand, azimuth_demand_input; 1: Sun tracking, demands from the geometry (4.4) on the tracking tolerance (4.5.1)"),
            Var::<Self>::real("tracking_tolerance", |m| &mut m.tracking_tolerance).tunable().of_type("Angle").range(0.0, 0.5)
                .describe("Pointing tolerance of the azimuth demand near the tether axis (4.5.1: 1.81 deg); 0 = exact demand"),
            Var::<Self>::real("azimuth_K0", |m| &mut m.azimuth_K0).tunable().range(0.0, 1e12)
                .describe("Azimuth gain K0 on the azimuth error, N.m/rad (4.8.1: 13.75e6; constrained design 13e6)"),
            Var::<Self>::real("azimuth_K1", |m| &mut m.azimuth_K1).tunable().unit("N.m.s/rad").range(0.0, 1e13)
                .describe("Azimuth gain K1 on the aerostat rate (4.8.1: 75.5e6; constrained design 306e6)"),
            Var::<Self>::boolean("torque_saturation", |m| &mut m.torque_saturation).tunable()
                .describe("Saturate the azimuth torque demand at torque_limit"),
            Var::<Self>::real("torque_limit", |m| &mut m.torque_limit).tunable().of_type("Torque").range(0.0, 1e12)
                .describe("Azimuth torque saturation (4.8.1: 71.5 kN m = 2200 N at 32.5 m)"),
            Var::<Self>::boolean("use_tether_input", |m| &mut m.use_tether_input).parameter()
                .describe("Use the tether_vector inputs (from Tether); false: fixed_tether_inclination/azimuth"),
            Var::<Self>::real("fixed_tether_inclination", |m| &mut m.fixed_tether_inclination).parameter().of_type("Angle").range(0.0, 1.5707963267948966)
                .describe("Inclination of the uppermost tether segment from the vertical when use_tether_input = false (limit condition 27.47 deg, mean wind 15.25 deg)"),
            Var::<Self>::real("fixed_tether_azimuth", |m| &mut m.fixed_tether_azimuth).parameter().of_type("Angle").range(-10.0, 10.0)
                .describe("Compass direction (clockwise from North) the fixed tether leans towards, i.e. of the aerostat from the anchor (pi = South)"),
            Var::<Self>::real("site_latitude", |m| &mut m.site_latitude).parameter().of_type("Angle").range(-1.5707963267948966, 1.5707963267948966)
                .describe("Geodetic latitude: the celestial pole about which the Sun's daily path turns, used by the tracking demand near the tether axis"),
            Var::<Self>::real("sun_min_elevation", |m| &mut m.sun_min_elevation).tunable().of_type("Angle").range(-1.6, 1.6)
                .describe("Sun tracking starts when the solar elevation reaches this (default: upper limb on the 6 km horizon, -2.752 deg); below it the azimuth is held and the elevation parked"),
            Var::<Self>::real("park_elevation", |m| &mut m.park_elevation).tunable().of_type("Angle").range(-10.0, 10.0)
                .describe("Elevation demand while the Sun is below sun_min_elevation"),
            Var::<Self>::real("sun_azimuth", |m| &mut m.sun_azimuth).input().of_type("Angle").range(-10.0, 10.0)
                .describe("Solar azimuth, clockwise from North (from Atmosphere.sun_azimuth)"),
            Var::<Self>::real("sun_elevation", |m| &mut m.sun_elevation).input().of_type("Angle").range(-1.6, 1.6)
                .describe("Solar elevation (from Atmosphere.sun_elevation)"),
            Var::<Self>::real("tether_vector_x", |m| &mut m.tether_vector_x).input().unit("1").range(-1.5, 1.5)
                .describe("Unit vector of the uppermost tether segment, pointing up, global x (North) (from Tether)"),
            Var::<Self>::real("tether_vector_y", |m| &mut m.tether_vector_y).input().unit("1").range(-1.5, 1.5)
                .describe("Tether unit vector, global y (West)"),
            Var::<Self>::real("tether_vector_z", |m| &mut m.tether_vector_z).input().unit("1").range(-1.5, 1.5)
                .describe("Tether unit vector, global z (up)"),
            Var::<Self>::real("azimuth_measured", |m| &mut m.azimuth_measured).input().of_type("Angle")
                .describe("Measured azimuth actuation theta_a, right-handed about the tether (from AzimuthDrive.azimuth; any number of turns)"),
            Var::<Self>::real("azimuth_rate_measured", |m| &mut m.azimuth_rate_measured).input().of_type("AngularVelocity").range(-100.0, 100.0)
                .describe("Measured azimuth rate (from AzimuthDrive.azimuth_rate)"),
            Var::<Self>::real("wheel_speed_measured", |m| &mut m.wheel_speed_measured).input().of_type("AngularVelocity").range(-1e4, 1e4)
                .describe("Measured reaction-wheel speed (from AzimuthDrive.wheel_speed; informational)"),
            Var::<Self>::real("azimuth_demand_input", |m| &mut m.azimuth_demand_input).input().of_type("Angle")
                .describe("Demanded azimuth actuation in pointing_mode 0"),
            Var::<Self>::real("azimuth_demand", |m| &mut m.azimuth_demand).output().of_type("Angle").depends_on(ALL_INPUTS)
                .describe("Azimuth demand theta_a,d used by the law (unwrapped within pi of azimuth_measured in Sun tracking)"),
            Var::<Self>::real("elevation_demand_used", |m| &mut m.elevation_demand_used).output().of_type("Angle").depends_on(ALL_INPUTS)
                .describe("Elevation demand used by the elevation law (input in mode 0, geometry in mode 1)"),
            Var::<Self>::real("azimuth_error", |m| &mut m.azimuth_error).output().of_type("Angle").depends_on(ALL_INPUTS)
                .describe("Azimuth error theta_a - theta_a,d wrapped to (-pi, pi] (first state of x)"),
            Var::<Self>::real("azimuth_error_deg", |m| &mut m.azimuth_error_deg).output().unit("deg").depends_on(ALL_INPUTS)
                .describe("Azimuth error in degrees (Figs 4.22-4.23)"),
            Var::<Self>::real("azimuth_torque_demand", |m| &mut m.azimuth_torque_demand).output().of_type("Torque").depends_on(TORQUE_INPUTS)
                .describe("Azimuth torque demand sat(-K x), x = [azimuth_error, azimuth_rate_measured] (to AzimuthDrive.torque_demand)"),
            Var::<Self>::boolean("azimuth_torque_saturated", |m| &mut m.azimuth_torque_saturated).output().discrete().depends_on(TORQUE_INPUTS)
                .describe("True while the torque demand is saturated"),
            Var::<Self>::real("pointing_vector_x", |m| &mut m.pointing_vector_x).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Array axis p from the measured actuation angles (eqs 4.10-4.11), global x"),
            Var::<Self>::real("pointing_vector_y", |m| &mut m.pointing_vector_y).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Array axis p, global y"),
            Var::<Self>::real("pointing_vector_z", |m| &mut m.pointing_vector_z).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Array axis p, global z"),
            Var::<Self>::real("pointing_error", |m| &mut m.pointing_error).output().of_type("Angle").depends_on(VIEW_INPUTS)
                .describe("Angle between p and the Sun vector s (= beta_s)"),
            Var::<Self>::real("pointing_error_deg", |m| &mut m.pointing_error_deg).output().unit("deg").depends_on(VIEW_INPUTS)
                .describe("Pointing error in degrees"),
            Var::<Self>::real("sun_body_x", |m| &mut m.sun_body_x).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Sun unit vector in the body frame (x_b = e x p, y_b = e, z_b = p), x"),
            Var::<Self>::real("sun_body_y", |m| &mut m.sun_body_y).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Sun unit vector in the body frame, y"),
            Var::<Self>::real("sun_body_z", |m| &mut m.sun_body_z).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Sun unit vector in the body frame, z (array axis) = cos beta_s"),
            Var::<Self>::real("ground_body_x", |m| &mut m.ground_body_x).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Downward vertical in the body frame, x"),
            Var::<Self>::real("ground_body_y", |m| &mut m.ground_body_y).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Downward vertical in the body frame, y"),
            Var::<Self>::real("ground_body_z", |m| &mut m.ground_body_z).output().unit("1").depends_on(VIEW_INPUTS)
                .describe("Downward vertical in the body frame, z = cos beta_g"),
            Var::<Self>::real("beta_s", |m| &mut m.beta_s).output().of_type("Angle").depends_on(VIEW_INPUTS)
                .describe("Pointing error beta_s between the array axis and the Sun (to SolarArray.pointing_error)"),
            Var::<Self>::real("beta_g", |m| &mut m.beta_g).output().of_type("Angle").depends_on(VIEW_INPUTS)
                .describe("Angle beta_g between the array axis and the downward vertical (to SolarArray.ground_angle)"),
            Var::<Self>::boolean("tracking_active", |m| &mut m.tracking_active).output().discrete().depends_on(&["sun_elevation"])
                .describe("True in Sun tracking while the Sun is above sun_min_elevation"),
            Var::<Self>::real("exact_azimuth_demand", |m| &mut m.exact_azimuth_demand).output().of_type("Angle").depends_on(ALL_INPUTS)
                .describe("Exact solution of p = s for the azimuth (no tolerance; for comparison)"),
            Var::<Self>::real("exact_elevation_demand", |m| &mut m.exact_elevation_demand).output().of_type("Angle").depends_on(ALL_INPUTS)
                .describe("Exact solution of p = s for the elevation"),
            Var::<Self>::real("tether_inclination", |m| &mut m.tether_inclination).output().of_type("Angle").depends_on(TETHER_INPUTS)
                .describe("Inclination of the tether vector used, from the vertical"),
            Var::<Self>::real("wheel_only_below", |m| &mut m.wheel_only_below).tunable().of_type("Torque").range(0.0, 1e4)
                .describe("Fig 4.36: demands below this go to the reaction wheel alone (110 N m)"),
            Var::<Self>::real("fans_only_above", |m| &mut m.fans_only_above).tunable().of_type("Torque").range(0.0, 1e5)
                .describe("Fig 4.36: demands above this go to the fans alone (220 N m); linear blend between"),
            Var::<Self>::boolean("wheel_unloading_measured", |m| &mut m.wheel_unloading_measured).input().discrete()
                .describe("AzimuthDrive.wheel_unloading: while true the fans take the whole demand (4.8.4)"),
            Var::<Self>::real("wheel_torque_command", |m| &mut m.wheel_torque_command).output().of_type("Torque").depends_on(ALLOC_INPUTS)
                .describe("Share of the azimuth torque demand given to the reaction wheel (Fig 4.36)"),
            Var::<Self>::real("fan_torque_command", |m| &mut m.fan_torque_command).output().of_type("Torque").depends_on(ALLOC_INPUTS)
                .describe("Share of the azimuth torque demand given to the fans (Fig 4.36)"),
            Var::<Self>::real("wheel_voltage_command", |m| &mut m.wheel_voltage_command).output().of_type("Voltage").depends_on(ALLOC_INPUTS)
                .describe("Reaction-wheel motor voltage for its share at the measured wheel speed (Table 4.6 motor)"),
            Var::<Self>::real("fan1_speed_setpoint", |m| &mut m.fan1_speed_setpoint).output().of_type("AngularVelocity").depends_on(ALLOC_INPUTS)
                .describe("Propeller speed set-point of fan 1 (thrust in +azimuth)"),
            Var::<Self>::real("fan2_speed_setpoint", |m| &mut m.fan2_speed_setpoint).output().of_type("AngularVelocity").depends_on(ALLOC_INPUTS)
                .describe("Propeller speed set-point of fan 2 (thrust in -azimuth)"),
        ]
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01, tolerance: None }
    }

    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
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
