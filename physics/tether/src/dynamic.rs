//! Dynamic lumped-mass tether (after Redi et al. 2011 / Aglietti 2009, thesis 2.3: 50 elements,
//! 51 nodes, the uppermost node carrying the aerostat).
//!
//! # Model
//! * Nodes 0..=N, node 0 = aerostat, node N = anchor (fixed). Element j joins nodes j−1 and j and
//!   has unstretched length l_e = l_teth/N.
//! * Node masses: tether mass μ l_e lumped half to each end of every element; node 0 adds the
//!   aerostat mass m_A and its added mass C_a ρ(z0) (4/3)π r³.
//! * Element j: Kelvin–Voigt axial force T = Y A (ε + η ε̇), ε = l/l_e − 1, ε̇ = ê·(v_{j−1} − v_j)/l_e,
//!   T ≥ 0 (no compression, the tether can go slack). Aerodynamics by eq 2.17 on the *relative*
//!   wind at the element midpoint, u = u_w(z_mid) − (v_{j−1} + v_j)/2, split half to each node.
//! * Gravity on every node; node 0 also gets the net lift L ẑ (input) and the aerostat drag of eq 2.12
//!   on the relative wind u_w(z0) − v0.
//! * Air density and mean-wind speed are re-sampled at the element midpoints and the aerostat at
//!   the start of each `step()` call and then every `air_refresh_s` (default 0.1 s) of simulated
//!   time inside it (the altitudes change by centimetres per refresh).
//!
//! # Integration
//! Explicit semi-implicit (symplectic) Euler, v ← v + h a(x, v); x ← x + h v, with sub-steps
//! h ≤ h_max = safety · h_crit, h_crit = (2/ω_max)(√(1+ζ²) − ζ), where ω_max = 2√(k/m) is the
//! highest axial mode of the chain (k = Y A/l_e, m = μ l_e) and ζ = c/√(k m) with c = Y A η / l_e.
//! For the baseline (N = 50) h_crit ≈ 13 ms and h ≈ 6.7 ms with the default safety 0.5. `step(dt)`
//! splits any dt into ⌈dt/h_max⌉ equal sub-steps; inputs are held constant over dt.
use crate::aero::{aerostat_drag, element_aero, WindField};
use crate::air::{AirProfile, IsaAir};
use crate::params::{along_hat, make_outputs, TetherInputs, TetherOutputs, TetherParams};
use crate::static_model::{solve_static, StaticOptions, StaticSolution};
use crate::vec3::V3;
use crate::TetherError;

/// Options of the dynamic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicOptions {
    /// Number of elements N (N+1 nodes). Default 50 (Redi).
    pub n_elements: usize,
    /// Fraction of the explicit stability limit used as sub-step (default 0.5).
    pub stability_safety: f64,
    /// Optional upper bound of the sub-step (s); the stability bound always applies.
    pub max_substep_s: Option<f64>,
    /// Interval of re-sampling the air profile along the tether (s).
    pub air_refresh_s: f64,
}

impl Default for DynamicOptions {
    fn default() -> Self {
        DynamicOptions { n_elements: 50, stability_safety: 0.5, max_substep_s: None, air_refresh_s: 0.1 }
    }
}

/// Most sub-steps one [`DynamicTether::step`] call does (≈ 1.9 h of simulated time at the
/// baseline 6.7 ms sub-step); a longer `dt` is refused by [`DynamicTether::try_step`] and
/// [`DynamicTether::step`] does nothing rather than loop for hours. Callers that bound their own
/// work (the FMU) check [`DynamicTether::substeps_for`] first.
pub const MAX_SUBSTEPS_PER_CALL: f64 = 1.0e6;

/// Number of leading header values in [`DynamicTether::to_vec`].
const HEADER: usize = 3;

/// Lumped-mass dynamic tether. `Clone` gives a full copy (FMU state save/restore); the dynamic
/// state can also be flattened with [`DynamicTether::to_vec`] / [`DynamicTether::from_slice`].
#[derive(Clone, Debug)]
pub struct DynamicTether<A: AirProfile + Clone = IsaAir> {
    params: TetherParams,
    air: A,
    opts: DynamicOptions,
    n: usize,
    le: f64,
    ea: f64,
    h_max: f64,
    /// Node masses without the aerostat added mass (kg).
    mass: Vec<f64>,
    // ---- state ----
    time: f64,
    wind_from_azimuth: f64,
    pos: Vec<V3>,
    vel: Vec<V3>,
    // ---- caches (derived, not state) ----
    rho_el: Vec<f64>,
    uw_el: Vec<f64>,
    rho0: f64,
    uw0: f64,
    force: Vec<V3>,
}

impl<A: AirProfile + Clone> DynamicTether<A> {
    /// Start from a static solution (any element count: positions are interpolated in unstretched
    /// arc length onto the dynamic grid), at rest. The anchor is put at the origin.
    pub fn from_static(
        params: TetherParams,
        air: A,
        opts: DynamicOptions,
        stat: &StaticSolution,
        inputs: &TetherInputs,
    ) -> Result<Self, TetherError> {
        let n = opts.n_elements;
        if n < 2 {
            return Err(TetherError::InvalidParameter("n_elements must be >= 2"));
        }
        if params.length_m.is_nan()
            || params.length_m <= 0.0
            || params.linear_density_kg_m.is_nan()
            || params.linear_density_kg_m <= 0.0
            || params.axial_stiffness_n().is_nan()
            || params.axial_stiffness_n() <= 0.0
        {
            return Err(TetherError::InvalidParameter("length, linear density and Y·A must be > 0"));
        }
        let le = params.length_m / n as f64;
        let ea = params.axial_stiffness_n();
        let mu_le = params.linear_density_kg_m * le;
        let mut mass = vec![mu_le; n + 1];
        mass[0] = 0.5 * mu_le + params.aerostat_mass_kg;
        mass[n] = 0.5 * mu_le;
        // explicit stability limit of the highest axial chain mode
        let k = ea / le;
        let c = ea * params.axial_damping_s / le;
        let omega = 2.0 * (k / mu_le).sqrt();
        let zeta = c / (k * mu_le).sqrt();
        let h_crit = 2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta);
        let mut h_max = opts.stability_safety * h_crit;
        if let Some(m) = opts.max_substep_s {
            h_max = h_max.min(m);
        }
        let mut pos: Vec<V3> = (0..=n).map(|i| stat.position_at(i as f64 * le)).collect();
        pos[n] = V3::ZERO;
        let mut me = DynamicTether {
            params,
            air,
            opts,
            n,
            le,
            ea,
            h_max,
            mass,
            time: 0.0,
            wind_from_azimuth: inputs.wind_from_azimuth_rad,
            pos,
            vel: vec![V3::ZERO; n + 1],
            rho_el: vec![0.0; n + 1],
            uw_el: vec![0.0; n + 1],
            rho0: 0.0,
            uw0: 0.0,
            force: vec![V3::ZERO; n + 1],
        };
        me.refresh_air();
        Ok(me)
    }

    /// Solve the static problem (RK4 scheme, same N) for `inputs` and start from it.
    pub fn new_at_equilibrium(
        params: TetherParams,
        air: A,
        opts: DynamicOptions,
        inputs: &TetherInputs,
    ) -> Result<Self, TetherError> {
        let so = StaticOptions { n_elements: opts.n_elements, ..StaticOptions::default() };
        let stat = solve_static(&params, &air, inputs, &so)?;
        Self::from_static(params, air, opts, &stat, inputs)
    }

    fn refresh_air(&mut self) {
        for j in 1..=self.n {
            let z = 0.5 * (self.pos[j - 1].z + self.pos[j].z);
            self.rho_el[j] = self.air.density(z);
            self.uw_el[j] = self.air.wind_speed(z);
        }
        self.rho0 = self.air.density(self.pos[0].z);
        self.uw0 = self.air.wind_speed(self.pos[0].z);
    }

    /// Net force on every node (fills `self.force`), returns nothing; node N's entry is the
    /// anchor reaction with opposite sign.
    fn compute_forces(&mut self, inputs: &TetherInputs, wind: &WindField) {
        let p = &self.params;
        let g = p.gravity_m_s2;
        for (f, m) in self.force.iter_mut().zip(&self.mass) {
            *f = V3::new(0.0, 0.0, -m * g);
        }
        // aerostat: net lift (B − w, eq 2.12; its own weight is inside L, so remove it from the
        // gravity term of node 0) and drag on the relative wind
        self.force[0].z += self.params.aerostat_mass_kg * g + inputs.net_lift_n;
        let u0 = wind.along * (wind.scale * self.uw0 + wind.gust) - self.vel[0];
        self.force[0] += aerostat_drag(p, self.rho0, u0);
        let inv_le = 1.0 / self.le;
        let eta = p.axial_damping_s;
        for j in 1..=self.n {
            let (a, b) = (j - 1, j);
            let d = self.pos[a] - self.pos[b];
            let l = d.norm();
            let e = d / l;
            let dv = self.vel[a] - self.vel[b];
            let eps = l * inv_le - 1.0;
            let epsdot = e.dot(dv) * inv_le;
            let t = (self.ea * (eps + eta * epsdot)).max(0.0);
            let uw = wind.along * (wind.scale * self.uw_el[j] + wind.gust);
            let urel = uw - (self.vel[a] + self.vel[b]) * 0.5;
            let fa = element_aero(p, self.rho_el[j], urel, e, l) * 0.5;
            self.force[a] += fa - e * t;
            self.force[b] += fa + e * t;
        }
    }

    /// Number of sub-steps [`Self::step`] takes for `dt` (as f64: may be huge or infinite).
    pub fn substeps_for(&self, dt: f64) -> f64 {
        (dt / self.h_max).ceil().max(1.0)
    }

    /// [`Self::step`], refusing a non-finite or negative `dt` or one needing more than
    /// [`MAX_SUBSTEPS_PER_CALL`] sub-steps (the state is then unchanged).
    pub fn try_step(&mut self, dt: f64, inputs: &TetherInputs) -> Result<TetherOutputs, TetherError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(TetherError::InvalidParameter("step must be finite and >= 0"));
        }
        if self.substeps_for(dt) > MAX_SUBSTEPS_PER_CALL {
            return Err(TetherError::InvalidParameter("step needs more than MAX_SUBSTEPS_PER_CALL sub-steps"));
        }
        Ok(self.step(dt, inputs))
    }

    /// Advance by `dt` seconds (any dt ≥ 0; split into equal sub-steps below the stability limit),
    /// with `inputs` held constant. Returns the outputs at the end of the step. A `dt` that
    /// [`Self::try_step`] refuses leaves the state unchanged.
    pub fn step(&mut self, dt: f64, inputs: &TetherInputs) -> TetherOutputs {
        if !(dt.is_finite() && self.substeps_for(dt) <= MAX_SUBSTEPS_PER_CALL) {
            return self.outputs();
        }
        self.wind_from_azimuth = inputs.wind_from_azimuth_rad;
        if dt > 0.0 {
            let wind = WindField::new(&self.params, &self.air, inputs);
            let nsub = (dt / self.h_max).ceil().max(1.0) as usize;
            let h = dt / nsub as f64;
            let refresh_every = ((self.opts.air_refresh_s / h).floor() as usize).max(1);
            let added_coeff = self.params.aerostat_added_mass_coeff * self.params.aerostat_volume_m3();
            for k in 0..nsub {
                if k % refresh_every == 0 {
                    self.refresh_air();
                }
                self.compute_forces(inputs, &wind);
                let m0 = self.mass[0] + added_coeff * self.rho0;
                self.vel[0] += self.force[0] * (h / m0);
                self.pos[0] += self.vel[0] * h;
                for i in 1..self.n {
                    self.vel[i] += self.force[i] * (h / self.mass[i]);
                    self.pos[i] += self.vel[i] * h;
                }
            }
            self.time += dt;
        }
        self.outputs()
    }

    fn element_tension(&self, j: usize) -> f64 {
        let d = self.pos[j - 1] - self.pos[j];
        let l = d.norm();
        let e = d / l;
        let epsdot = e.dot(self.vel[j - 1] - self.vel[j]) / self.le;
        (self.ea * (l / self.le - 1.0 + self.params.axial_damping_s * epsdot)).max(0.0)
    }

    /// Outputs of the current state.
    pub fn outputs(&self) -> TetherOutputs {
        make_outputs(
            self.pos[0],
            self.pos[1],
            self.element_tension(1),
            self.element_tension(self.n),
            along_hat(self.wind_from_azimuth),
        )
    }

    /// Simulated time (s) since the start.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Internal sub-step upper bound h_max (s).
    pub fn max_substep_s(&self) -> f64 {
        self.h_max
    }
    /// Number of elements N.
    pub fn n_elements(&self) -> usize {
        self.n
    }
    pub fn params(&self) -> &TetherParams {
        &self.params
    }
    pub fn air(&self) -> &A {
        &self.air
    }
    /// Node positions (m), node 0 aerostat … node N anchor.
    pub fn node_positions(&self) -> Vec<[f64; 3]> {
        self.pos.iter().map(|v| v.arr()).collect()
    }
    /// Node velocities (m/s).
    pub fn node_velocities(&self) -> Vec<[f64; 3]> {
        self.vel.iter().map(|v| v.arr()).collect()
    }
    /// Element tensions (N), element 1 (top) … N (anchor).
    pub fn element_tensions(&self) -> Vec<f64> {
        (1..=self.n).map(|j| self.element_tension(j)).collect()
    }

    /// Length of the flattened state: 3 header values + 6 (N+1).
    pub fn state_len(&self) -> usize {
        HEADER + 6 * (self.n + 1)
    }

    /// Full dynamic state as f64s: `[N, time, wind_from_azimuth, x0,y0,z0, …, xN,yN,zN,
    /// vx0,vy0,vz0, …, vxN,vyN,vzN]`. Parameters, options and air profile are not included (they are
    /// fixed for an instance). Restoring with [`Self::from_slice`] and stepping reproduces the
    /// original trajectory bit for bit.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.state_len());
        v.push(self.n as f64);
        v.push(self.time);
        v.push(self.wind_from_azimuth);
        for p in &self.pos {
            v.extend_from_slice(&[p.x, p.y, p.z]);
        }
        for p in &self.vel {
            v.extend_from_slice(&[p.x, p.y, p.z]);
        }
        v
    }

    /// Restore a state produced by [`Self::to_vec`] of an instance with the same N.
    pub fn from_slice(&mut self, s: &[f64]) -> Result<(), TetherError> {
        if s.len() != self.state_len() || s[0] != self.n as f64 {
            return Err(TetherError::StateLength { expected: self.state_len(), got: s.len() });
        }
        if s.iter().any(|x| !x.is_finite()) {
            return Err(TetherError::InvalidParameter("non-finite value in state"));
        }
        self.time = s[1];
        self.wind_from_azimuth = s[2];
        let m = self.n + 1;
        for i in 0..m {
            let o = HEADER + 3 * i;
            self.pos[i] = V3::new(s[o], s[o + 1], s[o + 2]);
            let o = HEADER + 3 * (m + i);
            self.vel[i] = V3::new(s[o], s[o + 1], s[o + 2]);
        }
        self.refresh_air();
        Ok(())
    }
}
