//! Clear-sky spectral irradiance at altitude (thesis §2.5.3–2.5.4), a
//! SMARTS2-style parametrised transmittance model integrated by the
//! trapezium rule over the 2002 wavelengths 280–4000 nm of the ASTM G173-03
//! extraterrestrial spectrum.
//!
//! Per wavelength λ and Sun zenith Z (airmasses from eq 2.42 with the
//! Table 2.4 coefficients of each extinction type):
//!
//! * extraterrestrial `E0(λ)`: ASTM G173-03 extraterrestrial column (Gueymard
//!   2004 basis, 1366.1 W/m² total) scaled to `solar_constant` (default
//!   I_ave = 1367.1 W/m², §2.5.2) and by (a/r)² (eq 2.35);
//! * Rayleigh: eq 2.53 with the 2002 SMARTS2 coefficients eq 2.55,
//!   `γr = (p/p0) / (n1 λ⁴ + n2 λ² + n3 + n4 λ⁻²)` (λ in µm; the thesis text
//!   lost the fraction bar: the polynomial is the *denominator*, as in
//!   Gueymard 2001 eq 3, which gives γr(500 nm) = 0.143 at sea level),
//!   Θr = exp(−Mr γr) (eq 2.56);
//! * aerosol: modified Ångström law eq 2.62 with exponents from Table 2.5
//!   (linear in RH between the tabulated humidities), λ0 = 500 nm, the
//!   tropospheric optical depth above h of eq 2.63 converted to 500 nm by
//!   eq 2.64, Θa = exp(−Ma γa) (eq 2.61);
//! * gases (eqs 2.57–2.60 in spirit): the SPECTRL2 absorption coefficients
//!   and band forms of Bird & Riordan (1986), linearly interpolated in λ from
//!   their 122-point table onto the G173 grid (held at the 300 nm values
//!   below 300 nm), each with its own Table 2.4 airmass and scaled to the air
//!   above h:
//!   water vapour `Θw = exp(−0.2385 aw W Mw / (1 + 20.07 aw W Mw)^0.45)`
//!   with precipitable water above h `W(h) = W0 exp(−(h − h_g)/H_w)`;
//!   ozone `Θo = exp(−ao O3 Mo)` with the whole column above h (tropospheric
//!   ozone, ~10 % of the column, is neglected — slightly conservative);
//!   uniformly mixed gases `Θu = exp(−1.41 au Mu' / (1 + 118.3 au Mu')^0.45)`,
//!   `Mu' = Mu p/p0` (O2 airmass row of Table 2.4).
//!   This replaces the thesis's SMARTS2 eq 2.59 water-vapour form (whose
//!   coefficients are in the SMARTS2 data files, not in the thesis).
//! * diffuse sky (§2.5.4 says "exactly the same as SMARTS2"; SMARTS2's
//!   diffuse algorithm is not given in the thesis, so the closely related
//!   SPECTRL2 formulation is used, Bird & Riordan 1986 eqs 3-1…3-17 as in
//!   NREL's spectrl2_2.c): Rayleigh part `Ir`, aerosol part `Ia` (forward
//!   scattering fraction Fs with asymmetry 0.65, single-scattering albedo
//!   ω(λ) = 0.945 exp(−0.095 ln²(λ/400))), ground–sky multiple reflection
//!   `Ig`, and the short-wave correction Cs, all for the column above h;
//! * ground-reflected `I_R` (the irradiance arriving from below on a
//!   downward-facing surface at h, used in eqs 3.11 and 5.15): global
//!   horizontal irradiance at the ground (same model at the ground altitude)
//!   times the albedo, attenuated through the 0…h layer along a diffuse path
//!   (airmass 1.66), counting absorption in full and scattering at one half
//!   (a two-stream assumption: half of the scattered light continues upward).
//!   This is this crate's own documented assumption; the thesis does not state
//!   its reflected-radiation formula.
//!
//! Airmasses ([`AirmassModel`]): by default the slant path of a spherical atmosphere from the
//! observer's altitude ([`crate::horizon`]), so from 6 km the beam reaches the observer until the
//! true zenith 90° + dip (≈ 92.49°); with the thesis' eq 2.42 the Sun sets at true elevation 0°.
//! Diffuse sky and ground-reflected light vanish at Z = 90° (their `cos Z` factor).

use crate::air::{isa_pressure, ISA_P0};

/// The ASTM G173-03 extraterrestrial spectrum as shipped in `data/`.
pub const G173_DATA: &str = include_str!("../data/astm_g173_etr.txt");
/// The SPECTRL2 absorption-coefficient table as shipped in `data/`.
pub const SPECTRL2_DATA: &str = include_str!("../data/spectrl2_absorption.txt");
/// Total of the G173 extraterrestrial spectrum (Gueymard 2004), W/m².
pub const G173_SOLAR_CONSTANT: f64 = 1366.1;

/// Parse whitespace-separated numeric rows, skipping `#` comments.
fn parse_table(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|v| v.parse::<f64>().expect("numeric data")).collect())
        .collect()
}

/// (wavelength nm, E0 W/m²/nm) of the G173 extraterrestrial spectrum, 2002 rows.
pub fn g173_extraterrestrial() -> (Vec<f64>, Vec<f64>) {
    let t = parse_table(G173_DATA);
    (t.iter().map(|r| r[0]).collect(), t.iter().map(|r| r[1]).collect())
}

/// Trapezium-rule weights for a non-uniform grid (∫f ≈ Σ w_i f_i).
pub fn trapezium_weights(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut w = vec![0.0; n];
    for i in 0..n - 1 {
        let h = x[i + 1] - x[i];
        w[i] += 0.5 * h;
        w[i + 1] += 0.5 * h;
    }
    w
}

/// Linear interpolation in a sorted table, holding the end values.
pub fn interp_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    physics_core::interp::linear(xs, ys, x)
}

/// Relative airmass of thesis eq 2.42 (Gueymard 1995 / Kasten–Young form):
/// `M(Z) = 1 / (cos Z + n1 Z^n2 (n3 − Z)^n4)`, Z in **degrees**.
pub fn airmass_eq_2_42(zenith_deg: f64, n: &[f64; 4]) -> f64 {
    let z = zenith_deg.clamp(0.0, 90.0);
    1.0 / (z.to_radians().cos() + n[0] * z.powf(n[1]) * (n[2] - z).powf(n[3]))
}

/// Table 2.4 airmass coefficients (Gueymard 1995) used here.
pub mod airmass_coefficients {
    pub const RAYLEIGH: [f64; 4] = [0.48353, 0.095846, 96.741, -1.7540];
    pub const AEROSOL: [f64; 4] = [0.16851, 0.18198, 95.318, -1.9542];
    pub const WATER_VAPOUR: [f64; 4] = [0.10648, 0.11423, 93.781, -1.9203];
    pub const NITROGEN: [f64; 4] = [0.38155, 8.871e-5, 95.195, -1.8053];
    pub const OXYGEN: [f64; 4] = [0.65779, 0.064713, 96.974, -1.8084];
    pub const OZONE: [f64; 4] = [1.0651, 0.6379, 101.80, -2.2694];
    pub const CARBON_DIOXIDE: [f64; 4] = [0.65786, 0.064688, 96.974, -1.8083];
}

/// Rayleigh optical depth, eq 2.53 with the SMARTS2 (2002) coefficients of
/// eq 2.55; λ in µm.
pub fn rayleigh_optical_depth(wavelength_um: f64, pressure_ratio: f64) -> f64 {
    let l2 = wavelength_um * wavelength_um;
    pressure_ratio / (117.3405 * l2 * l2 - 1.5107 * l2 + 0.017535 - 8.7743e-4 / l2)
}

/// Aerosol model of Table 2.5 (Shettle & Fenn 1979 via Gueymard 1995).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AerosolType {
    Rural,
    Urban,
    Maritime,
    Tropospheric,
}

const TABLE_2_5_RH: [f64; 8] = [0.0, 50.0, 70.0, 80.0, 90.0, 95.0, 98.0, 99.0];
const TABLE_2_5: [[[f64; 8]; 2]; 4] = [
    [
        [0.933, 0.932, 0.928, 0.902, 0.844, 0.804, 0.721, 0.659],
        [1.444, 1.441, 1.428, 1.376, 1.377, 1.371, 1.205, 1.134],
    ],
    [
        [0.822, 0.827, 0.838, 0.829, 0.779, 0.705, 0.583, 0.492],
        [1.167, 1.171, 1.186, 1.229, 1.256, 1.252, 1.197, 1.127],
    ],
    [
        [0.468, 0.449, 0.378, 0.226, 0.232, 0.195, 0.141, 0.107],
        [0.626, 0.598, 0.508, 0.286, 0.246, 0.175, 0.098, 0.053],
    ],
    [
        [1.010, 1.008, 1.005, 0.980, 0.911, 0.864, 0.797, 0.736],
        [2.389, 2.379, 2.357, 2.262, 2.130, 2.058, 1.962, 1.881],
    ],
];

/// Ångström exponents (n for λ < 500 nm, n for λ ≥ 500 nm) of Table 2.5,
/// linearly interpolated in relative humidity (%), clamped to 0–99 %.
pub fn angstrom_exponents(kind: AerosolType, rh_percent: f64) -> (f64, f64) {
    let row = &TABLE_2_5[kind as usize];
    let rh = rh_percent.clamp(0.0, 99.0);
    (interp_linear(&TABLE_2_5_RH, &row[0], rh), interp_linear(&TABLE_2_5_RH, &row[1], rh))
}

/// Tropospheric aerosol optical depth at 550 nm above altitude h, eq 2.63:
/// `γa(550) = exp(−3.2755 − 0.15078 h[km])`.
pub fn aerosol_od550_eq_2_63(altitude_m: f64) -> f64 {
    (-3.2755 - 0.15078 * altitude_m * 1e-3).exp()
}

/// Aerosol optical depth at λ (nm), eqs 2.62 and 2.64: γa(500) = 1.1^n γa(550)
/// with the λ ≥ 500 nm exponent, then γa(λ) = (500/λ)^n γa(500) with the
/// exponent of λ's band.
pub fn aerosol_optical_depth(wavelength_nm: f64, od550: f64, exponents: (f64, f64)) -> f64 {
    let od500 = 1.1f64.powf(exponents.1) * od550;
    let n = if wavelength_nm < 500.0 { exponents.0 } else { exponents.1 };
    (500.0 / wavelength_nm).powf(n) * od500
}

/// Parameters of the clear-sky model (all overridable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearSkyParams {
    /// Irradiance at 1 AU to which the G173 spectrum is scaled, W/m².
    pub solar_constant: f64,
    /// Broadband ground albedo (thesis §4.10.1.3: soil, grass, water < 0.4).
    pub ground_albedo: f64,
    /// Ground altitude above sea level, m.
    pub ground_altitude_m: f64,
    /// Precipitable water above the ground, cm (default 1.4164 cm: SMARTS
    /// U.S. Standard Atmosphere).
    pub precipitable_water_cm: f64,
    /// Scale height of water vapour, m (≈ 2 km).
    pub water_vapour_scale_height_m: f64,
    /// Total ozone column, atm-cm (default 0.3438: SMARTS U.S. Std Atm).
    pub ozone_atm_cm: f64,
    /// Aerosol model for the Ångström exponents (Table 2.5).
    pub aerosol: AerosolType,
    /// Relative humidity for Table 2.5, % (default §2.6.2 mean 40.77 %).
    pub aerosol_relative_humidity_percent: f64,
    /// Aerosol single-scattering albedo at 400 nm (SPECTRL2 rural 0.945).
    pub aerosol_ssa_400: f64,
    /// SPECTRL2 wavelength-variation factor of ω (0.095).
    pub aerosol_ssa_variation: f64,
    /// Aerosol asymmetry factor (0.65).
    pub aerosol_asymmetry: f64,
    /// Add the ground–sky multiple reflection (SPECTRL2 `Ig`, with `ground_albedo`) to the diffuse
    /// sky `I_S` at the observer (default true). The thesis does not say; its Table 5.4 `I_S`
    /// (26.34 W/m²) is closer to the value without it.
    pub sky_ground_multiple_reflection: bool,
    /// Airmasses: the slant path of a spherical atmosphere seen from the observer's altitude
    /// (default; the Sun stays visible down to the horizon dip) or the thesis' eq 2.42 sea-level
    /// fits (Sun set at true elevation 0°).
    pub airmass: AirmassModel,
    /// Refract the slant path ([`AirmassModel::SlantPath`] only): the beam of a Sun at true zenith
    /// `Z_t` arrives at the apparent zenith `Z_a` with `Z_t = Z_a + bending(Z_a)`
    /// ([`crate::horizon::refraction_bending`]); airmasses along `Z_a`; visible to the grazing ray's
    /// `Z_t` (default false: straight rays, geometric horizon).
    pub refraction: bool,
}

/// How the relative airmasses of the clear-sky model are obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AirmassModel {
    /// Thesis eq 2.42 with the Table 2.4 coefficients (sea-level fits), zero irradiance for a true
    /// zenith ≥ 90°.
    Eq242,
    /// Numerical slant-path integral from the observer's altitude through the ISA density (Rayleigh,
    /// mixed gases), exponential aerosol and water-vapour profiles and a 22 km ozone shell
    /// ([`crate::horizon`]); the beam reaches the observer down to the horizon dip (**default**).
    #[default]
    SlantPath,
}

impl Default for ClearSkyParams {
    fn default() -> Self {
        Self {
            solar_constant: crate::orbit::I_AVE,
            ground_albedo: 0.2,
            ground_altitude_m: 0.0,
            precipitable_water_cm: 1.4164,
            water_vapour_scale_height_m: 2000.0,
            ozone_atm_cm: 0.3438,
            aerosol: AerosolType::Tropospheric,
            aerosol_relative_humidity_percent: crate::air::MEAN_RH_6KM_PERCENT,
            aerosol_ssa_400: 0.945,
            aerosol_ssa_variation: 0.095,
            aerosol_asymmetry: 0.65,
            sky_ground_multiple_reflection: true,
            airmass: AirmassModel::default(),
            refraction: false,
        }
    }
}

/// Broadband clear-sky irradiances, W/m².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClearSkyIrradiance {
    /// Direct normal I_D.
    pub direct_normal: f64,
    /// Diffuse sky irradiance on a horizontal, upward-facing surface I_S.
    pub diffuse: f64,
    /// Ground-reflected irradiance on a horizontal, downward-facing surface I_R.
    pub reflected: f64,
    /// Extraterrestrial irradiance in the 280–4000 nm band.
    pub extraterrestrial_band: f64,
}

/// Per-wavelength optical properties of the air column above some altitude.
#[derive(Debug, Clone)]
struct Column {
    tau_r: Vec<f64>,
    tau_a: Vec<f64>,
    ssa: Vec<f64>,
    /// aw · W (water vapour, cm⁻¹ · cm)
    aw_w: Vec<f64>,
    /// ao · O3
    ao_o3: Vec<f64>,
    /// au · p/p0
    au_p: Vec<f64>,
    /// Sky reflectivity r_s (SPECTRL2 eq 3-8, primed terms at M = 1.8).
    rs: Vec<f64>,
}

fn water_band(x: f64) -> f64 {
    if x > 0.0 {
        0.2385 * x / (1.0 + 20.07 * x).powf(0.45)
    } else {
        0.0
    }
}

fn mixed_band(y: f64) -> f64 {
    if y > 0.0 {
        1.41 * y / (1.0 + 118.3 * y).powf(0.45)
    } else {
        0.0
    }
}

/// Full (spectral) clear-sky model for a fixed observer altitude and atmosphere.
/// Construction precomputes all Z-independent spectral quantities.
#[derive(Debug, Clone)]
pub struct ClearSkyModel {
    pub params: ClearSkyParams,
    pub altitude_m: f64,
    pub wavelength_nm: Vec<f64>,
    /// E0(λ) × trapezium weight, scaled to `solar_constant` at 1 AU.
    e0w: Vec<f64>,
    cs: Vec<f64>,
    above: Column,
    ground: Column,
    /// Transmittance of the ground…h layer for the upward diffuse flux.
    layer_t: Vec<f64>,
    afs: f64,
    bfs: f64,
    /// Ground altitude used for the ground column's slant path, m.
    ground_altitude_m: f64,
    /// Vertical columns above the observer and above the ground for the slant-path species.
    vertical_columns: [[f64; 5]; 2],
}

/// Species of the five airmasses (Rayleigh, aerosol, water vapour, ozone, mixed gases).
fn airmass_species(p: &ClearSkyParams) -> [crate::horizon::Species; 5] {
    use crate::horizon::{Species, AEROSOL_SCALE_HEIGHT_M};
    [
        Species::Air,
        Species::Exponential { scale_height_m: AEROSOL_SCALE_HEIGHT_M },
        Species::Exponential { scale_height_m: p.water_vapour_scale_height_m },
        Species::OzoneShell,
        Species::Air,
    ]
}

impl ClearSkyModel {
    /// Build the model at `altitude_m` using ISA pressure ratios (eq 2.66).
    pub fn new(params: ClearSkyParams, altitude_m: f64) -> Self {
        let pr_h = isa_pressure(altitude_m) / ISA_P0;
        let pr_g = isa_pressure(params.ground_altitude_m) / ISA_P0;
        Self::with_pressure_ratios(params, altitude_m, pr_h, pr_g)
    }

    /// Build the model with explicit pressure ratios p(h)/p0 at the observer
    /// and at the ground (e.g. from the site air model).
    pub fn with_pressure_ratios(params: ClearSkyParams, altitude_m: f64, pr_h: f64, pr_g: f64) -> Self {
        let (wl, e0) = g173_extraterrestrial();
        let w = trapezium_weights(&wl);
        let scale = params.solar_constant / G173_SOLAR_CONSTANT;
        let e0w: Vec<f64> = e0.iter().zip(&w).map(|(e, w)| e * w * scale).collect();
        let abs = parse_table(SPECTRL2_DATA);
        let awl: Vec<f64> = abs.iter().map(|r| r[0]).collect();
        let aw: Vec<f64> = abs.iter().map(|r| r[1]).collect();
        let ao: Vec<f64> = abs.iter().map(|r| r[2]).collect();
        let au: Vec<f64> = abs.iter().map(|r| r[3]).collect();
        let exps = angstrom_exponents(params.aerosol, params.aerosol_relative_humidity_percent);
        let g = params.aerosol_asymmetry;
        let alg = (1.0 - g).ln();
        let afs = alg * (1.459 + alg * (0.1595 + alg * 0.4129));
        let bfs = alg * (0.0783 + alg * (-0.3824 - alg * 0.5874));
        let fsp = 1.0 - 0.5 * ((afs + bfs / 1.8) / 1.8).exp();

        let h_above_ground = (altitude_m - params.ground_altitude_m).max(0.0);
        let w_h = params.precipitable_water_cm * (-h_above_ground / params.water_vapour_scale_height_m).exp();
        let w_g = params.precipitable_water_cm;
        let od550_h = aerosol_od550_eq_2_63(altitude_m);
        let od550_g = aerosol_od550_eq_2_63(params.ground_altitude_m);

        let make_column = |pr: f64, w_cm: f64, od550: f64| {
            let n = wl.len();
            let mut c = Column {
                tau_r: Vec::with_capacity(n),
                tau_a: Vec::with_capacity(n),
                ssa: Vec::with_capacity(n),
                aw_w: Vec::with_capacity(n),
                ao_o3: Vec::with_capacity(n),
                au_p: Vec::with_capacity(n),
                rs: Vec::with_capacity(n),
            };
            for &l in &wl {
                let tr = rayleigh_optical_depth(l * 1e-3, pr);
                let ta = aerosol_optical_depth(l, od550, exps);
                let om = params.aerosol_ssa_400 * (-params.aerosol_ssa_variation * (l / 400.0).ln().powi(2)).exp();
                let aww = interp_linear(&awl, &aw, l) * w_cm;
                let aoo = interp_linear(&awl, &ao, l) * params.ozone_atm_cm;
                let aup = interp_linear(&awl, &au, l) * pr;
                // Primed transmittances at M = 1.8 (SPECTRL2 eq 3-8, spectrl2_2.c form).
                let m = 1.8;
                let trp = (-m * tr).exp();
                let tasp = (-m * om * ta).exp();
                let taap = (-m * (1.0 - om) * ta).exp();
                let twp = (-water_band(aww * m)).exp();
                let tup = (-mixed_band(aup * m)).exp();
                let rs = tup * twp * taap * (0.5 * (1.0 - trp) + (1.0 - fsp) * trp * (1.0 - tasp));
                c.tau_r.push(tr);
                c.tau_a.push(ta);
                c.ssa.push(om);
                c.aw_w.push(aww);
                c.ao_o3.push(aoo);
                c.au_p.push(aup);
                c.rs.push(rs);
            }
            c
        };
        let above = make_column(pr_h, w_h, od550_h);
        let ground = make_column(pr_g, w_g, od550_g);
        // Ground…h layer transmittance for upward diffuse flux (airmass 1.66).
        let md = 1.66;
        let layer_t = (0..wl.len())
            .map(|i| {
                let d_r = (ground.tau_r[i] - above.tau_r[i]).max(0.0);
                let d_a = (ground.tau_a[i] - above.tau_a[i]).max(0.0);
                let om = ground.ssa[i];
                let tau_eff = 0.5 * d_r + (1.0 - 0.5 * om) * d_a;
                let d_w = (ground.aw_w[i] - above.aw_w[i]).max(0.0);
                let d_u = (ground.au_p[i] - above.au_p[i]).max(0.0);
                (-(md * tau_eff) - water_band(d_w * md) - mixed_band(d_u * md)).exp()
            })
            .collect();
        let cs = wl.iter().map(|&l| if l <= 450.0 { ((l + 550.0) / 1000.0).powf(1.8) } else { 1.0 }).collect();
        let species = airmass_species(&params);
        let vcol = |h: f64| species.map(|sp| crate::horizon::slant_column(sp, h, 0.0, 0.0).unwrap_or(0.0));
        let vertical_columns = [vcol(altitude_m), vcol(params.ground_altitude_m)];
        Self {
            params,
            altitude_m,
            wavelength_nm: wl,
            e0w,
            cs,
            above,
            ground,
            layer_t,
            afs,
            bfs,
            ground_altitude_m: params.ground_altitude_m,
            vertical_columns,
        }
    }

    /// Largest true zenith angle (deg) at which the beam reaches the observer: 90° + the horizon
    /// dip for [`AirmassModel::SlantPath`], 90° for [`AirmassModel::Eq242`].
    pub fn zenith_limit_deg(&self) -> f64 {
        match self.params.airmass {
            AirmassModel::Eq242 => 90.0,
            AirmassModel::SlantPath => {
                crate::horizon::true_zenith_limit(self.altitude_m, self.params.refraction).to_degrees()
            }
        }
    }

    /// Relative airmasses `[Rayleigh, aerosol, water vapour, ozone, mixed gases]` at true zenith
    /// `zenith_deg` for the observer (`ground = false`) or the ground column; `None` if the beam
    /// does not reach it.
    pub fn airmasses(&self, zenith_deg: f64, ground: bool) -> Option<[f64; 5]> {
        use airmass_coefficients as ac;
        match self.params.airmass {
            AirmassModel::Eq242 => {
                if zenith_deg >= 90.0 {
                    return None;
                }
                Some(
                    [ac::RAYLEIGH, ac::AEROSOL, ac::WATER_VAPOUR, ac::OZONE, ac::OXYGEN]
                        .map(|c| airmass_eq_2_42(zenith_deg, &c)),
                )
            }
            AirmassModel::SlantPath => {
                // The Earth's surface is taken at sea level for the ray geometry (terrain ignored).
                let species = airmass_species(&self.params);
                let (h, v) = if ground {
                    (self.ground_altitude_m, &self.vertical_columns[1])
                } else {
                    (self.altitude_m, &self.vertical_columns[0])
                };
                let z = zenith_deg.to_radians();
                let z = if self.params.refraction { crate::horizon::apparent_zenith(h, z)? } else { z };
                let mut m = [0.0; 5];
                for i in 0..5 {
                    let s = crate::horizon::slant_column(species[i], h, z, 0.0)?;
                    m[i] = if v[i] > 0.0 { s / v[i] } else { 1.0 };
                }
                Some(m)
            }
        }
    }

    /// In-band extraterrestrial irradiance at 1 AU (W/m²).
    pub fn extraterrestrial_band_1au(&self) -> f64 {
        self.e0w.iter().sum()
    }

    /// Spectral sums for one column: returns (direct normal, diffuse) and,
    /// if `ghi_out` is given, the per-λ global horizontal spectral values × weight.
    /// `m` = airmasses `[Rayleigh, aerosol, water vapour, ozone, mixed]`. Below the horizontal
    /// (`cos Z ≤ 0`, possible from altitude) only the direct beam remains: the SPECTRL2 diffuse
    /// terms carry the factor `cos Z` and vanish continuously at Z = 90°.
    fn column_sums(
        &self,
        col: &Column,
        zenith_deg: f64,
        m: [f64; 5],
        rg: f64,
        mut ghi_out: Option<&mut Vec<f64>>,
    ) -> (f64, f64) {
        let [mr, ma, mw, mo, mu] = m;
        let cosz = zenith_deg.to_radians().cos().max(0.0);
        let fs = 1.0 - 0.5 * ((self.afs + self.bfs * cosz) * cosz).exp();
        let (mut sum_d, mut sum_s) = (0.0, 0.0);
        if let Some(g) = ghi_out.as_deref_mut() {
            g.clear();
        }
        for i in 0..self.e0w.len() {
            let e = self.e0w[i];
            let tr = col.tau_r[i];
            let ta = col.tau_a[i];
            let om = col.ssa[i];
            let gas = col.ao_o3[i] * mo + water_band(col.aw_w[i] * mw) + mixed_band(col.au_p[i] * mu);
            let id = e * (-(mr * tr + ma * ta + gas)).exp();
            let common = e * cosz * (-(gas + (1.0 - om) * ta * ma)).exp();
            let tas = (-om * ta * ma).exp();
            let ir = common * (1.0 - (-0.95 * mr * tr).exp()) * 0.5;
            let ia = common * (-1.5 * mr * tr).exp() * (1.0 - tas) * fs;
            let rsg = col.rs[i] * rg;
            let ig = (id * cosz + ir + ia) * rsg / (1.0 - rsg);
            let is = (ir + ia + ig) * self.cs[i];
            sum_d += id;
            sum_s += is;
            if let Some(g) = ghi_out.as_deref_mut() {
                g.push(id * cosz + is);
            }
        }
        (sum_d, sum_s)
    }

    /// Full spectral evaluation (≈ 4000 wavelength-column evaluations) for
    /// true zenith angle `zenith` (rad) and inverse-square factor
    /// `distance_factor` = (a/r)².
    pub fn evaluate(&self, zenith: f64, distance_factor: f64) -> ClearSkyIrradiance {
        let etr = self.extraterrestrial_band_1au() * distance_factor;
        let zd = zenith.to_degrees().abs();
        let Some(m) = self.airmasses(zd, false) else {
            return ClearSkyIrradiance { extraterrestrial_band: etr, ..Default::default() };
        };
        let rg_sky = if self.params.sky_ground_multiple_reflection { self.params.ground_albedo } else { 0.0 };
        let (d, s) = self.column_sums(&self.above, zd, m, rg_sky, None);
        // Ground-reflected light needs the Sun above the ground's horizon.
        let r = match self.airmasses(zd, true) {
            Some(mg) if zd < 90.0 => {
                let mut ghi = Vec::with_capacity(self.e0w.len());
                self.column_sums(&self.ground, zd, mg, self.params.ground_albedo, Some(&mut ghi));
                ghi.iter().zip(&self.layer_t).map(|(g, t)| g * t).sum::<f64>() * self.params.ground_albedo
            }
            _ => 0.0,
        };
        ClearSkyIrradiance {
            direct_normal: d * distance_factor,
            diffuse: s * distance_factor,
            reflected: r * distance_factor,
            extraterrestrial_band: etr,
        }
    }
}

/// Cached evaluator: I_D, I_S, I_R at 1 AU tabulated against zenith angle on
/// a uniform grid (default 0.5°) over 0–90° and interpolated with a cubic
/// spline; the grid is mirrored about Z = 0 (the functions are even in Z)
/// and uses a clamped end slope at 90° obtained from the full model.
/// Result is scaled by the distance factor (exact: the model is linear in E0).
/// Tested error bound: see `cached_matches_full_model` (< 0.1 % relative for
/// true elevations ≥ 1°, and < 0.1 % of the zenith value everywhere).
#[derive(Debug, Clone)]
pub struct CachedClearSky {
    step_deg: f64,
    inv_step: f64,
    /// First node index corresponding to Z = 0 (mirrored nodes before it).
    offset: usize,
    y: Vec<[f64; 3]>,
    m: Vec<[f64; 3]>,
    etr_1au: f64,
    /// Near the horizon (Z ≥ [`Self::TAIL_START_DEG`]) the irradiances fall steeply: linear
    /// interpolation on a fine grid up to the zenith limit (90° + dip with the slant path).
    tail: Vec<[f64; 3]>,
    zenith_limit_deg: f64,
}

impl CachedClearSky {
    /// Default zenith grid step (degrees).
    pub const DEFAULT_STEP_DEG: f64 = 0.5;
    /// Start of the fine near-horizon table (degrees).
    pub const TAIL_START_DEG: f64 = 89.0;
    /// Step of the near-horizon table (degrees).
    pub const TAIL_STEP_DEG: f64 = 0.02;

    /// Tabulate `model` with zenith step `step_deg` (90/step must be an integer).
    pub fn new(model: &ClearSkyModel, step_deg: f64) -> Self {
        let n = (90.0 / step_deg).round() as usize;
        let offset = 3;
        let mut base = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let z = (k as f64 * step_deg).min(90.0 - 1e-9);
            let r = model.evaluate(z.to_radians(), 1.0);
            base.push([r.direct_normal, r.diffuse, r.reflected]);
        }
        // End slope at 90° from a one-sided difference of the full model.
        let d = 1e-3;
        let a = model.evaluate((90.0 - d - 1e-9f64).to_radians(), 1.0);
        let b = model.evaluate((90.0 - 1e-9f64).to_radians(), 1.0);
        let slope_end =
            [(b.direct_normal - a.direct_normal) / d, (b.diffuse - a.diffuse) / d, (b.reflected - a.reflected) / d];
        let mut y = Vec::with_capacity(n + 1 + offset);
        for k in (1..=offset).rev() {
            y.push(base[k]);
        }
        y.extend_from_slice(&base);
        let m = spline_second_derivatives(&y, step_deg, slope_end);
        let zenith_limit_deg = model.zenith_limit_deg();
        let nt = ((zenith_limit_deg - Self::TAIL_START_DEG) / Self::TAIL_STEP_DEG).ceil() as usize;
        let tail = (0..=nt)
            .map(|k| {
                let z = (Self::TAIL_START_DEG + k as f64 * Self::TAIL_STEP_DEG).min(zenith_limit_deg - 1e-9);
                let r = model.evaluate(z.to_radians(), 1.0);
                [r.direct_normal, r.diffuse, r.reflected]
            })
            .collect();
        Self {
            step_deg,
            inv_step: 1.0 / step_deg,
            offset,
            y,
            m,
            etr_1au: model.extraterrestrial_band_1au(),
            tail,
            zenith_limit_deg,
        }
    }

    /// Interpolated irradiances for true zenith `zenith` (rad).
    #[inline]
    pub fn evaluate(&self, zenith: f64, distance_factor: f64) -> ClearSkyIrradiance {
        let etr = self.etr_1au * distance_factor;
        let zd = zenith.to_degrees().abs();
        if !(zd < self.zenith_limit_deg) {
            return ClearSkyIrradiance { extraterrestrial_band: etr, ..Default::default() };
        }
        if zd >= Self::TAIL_START_DEG {
            let x = (zd - Self::TAIL_START_DEG) / Self::TAIL_STEP_DEG;
            let i = (x as usize).min(self.tail.len() - 2);
            let t = (x - i as f64).min(1.0);
            let (a, b) = (&self.tail[i], &self.tail[i + 1]);
            let f = |k: usize| ((1.0 - t) * a[k] + t * b[k]).max(0.0) * distance_factor;
            return ClearSkyIrradiance {
                direct_normal: f(0),
                diffuse: f(1),
                reflected: f(2),
                extraterrestrial_band: etr,
            };
        }
        let x = zd * self.inv_step;
        let i = (x as usize).min(self.y.len() - self.offset - 2) + self.offset;
        let t = x - (i - self.offset) as f64;
        let u = 1.0 - t;
        let h2 = self.step_deg * self.step_deg / 6.0;
        let ca = (u * u * u - u) * h2;
        let cb = (t * t * t - t) * h2;
        let (y0, y1, m0, m1) = (&self.y[i], &self.y[i + 1], &self.m[i], &self.m[i + 1]);
        let f = |k: usize| (u * y0[k] + t * y1[k] + ca * m0[k] + cb * m1[k]).max(0.0) * distance_factor;
        ClearSkyIrradiance { direct_normal: f(0), diffuse: f(1), reflected: f(2), extraterrestrial_band: etr }
    }
}

/// Second derivatives of a cubic spline on a uniform grid, natural at the
/// start and clamped (given first derivative) at the end (Thomas algorithm).
fn spline_second_derivatives(y: &[[f64; 3]], h: f64, slope_end: [f64; 3]) -> Vec<[f64; 3]> {
    let n = y.len();
    let mut m = vec![[0.0; 3]; n];
    for k in 0..3 {
        // Equations: m0 = 0; (m_{i-1} + 4 m_i + m_{i+1}) = 6/h² (y_{i+1} − 2y_i + y_{i−1});
        // end: m_{n−2} + 2 m_{n−1} = 6/h (s_end − (y_{n−1} − y_{n−2})/h)/h.
        let mut diag = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        let mut sub = vec![0.0; n];
        let mut sup = vec![0.0; n];
        diag[0] = 1.0;
        for i in 1..n - 1 {
            sub[i] = 1.0;
            diag[i] = 4.0;
            sup[i] = 1.0;
            rhs[i] = 6.0 / (h * h) * (y[i + 1][k] - 2.0 * y[i][k] + y[i - 1][k]);
        }
        sub[n - 1] = 1.0;
        diag[n - 1] = 2.0;
        rhs[n - 1] = 6.0 / h * (slope_end[k] - (y[n - 1][k] - y[n - 2][k]) / h);
        for i in 1..n {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        m[n - 1][k] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i][k] = (rhs[i] - sup[i] * m[i + 1][k]) / diag[i];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit;
    use crate::sun::{sun_position_psa, PSA_2020};
    use crate::time::{UtcDateTime, JD_J2000};
    use std::sync::OnceLock;

    fn model_6km() -> &'static ClearSkyModel {
        static M: OnceLock<ClearSkyModel> = OnceLock::new();
        M.get_or_init(|| ClearSkyModel::new(ClearSkyParams::default(), 6000.0))
    }

    /// Planck spectral radiance shape B(λ, T) (arbitrary scale), λ in nm.
    fn planck(l_nm: f64, t: f64) -> f64 {
        let l = l_nm * 1e-9;
        let c2 = 1.438_776_877e-2; // m·K
        1.0 / (l.powi(5) * ((c2 / (l * t)).exp() - 1.0))
    }

    #[test]
    fn g173_data_and_tails() {
        let (wl, e0) = g173_extraterrestrial();
        assert_eq!(wl.len(), 2002);
        assert_eq!((wl[0], wl[2001]), (280.0, 4000.0));
        assert!(wl.windows(2).all(|w| w[1] > w[0]));
        let band: f64 = trapezium_weights(&wl).iter().zip(&e0).map(|(w, e)| w * e).sum();
        // G173 extraterrestrial in 280–4000 nm (ASTM G173 / Gueymard 2004).
        assert!((band - 1347.9).abs() < 1.0, "band {band}");
        let missing = 1.0 - band / G173_SOLAR_CONSTANT;
        // Long-wave tail: Planck 5778 K scaled to E0(4000 nm), integrated to 1 mm.
        let k = e0[2001] / planck(4000.0, 5778.0);
        let mut tail = 0.0;
        let mut l: f64 = 4000.0;
        while l < 1e6 {
            let h = l * 0.001;
            tail += 0.5 * h * (k * planck(l, 5778.0) + k * planck(l + h, 5778.0));
            l += h;
        }
        let above = tail / G173_SOLAR_CONSTANT;
        let below = missing - above;
        // Thesis §2.5.3: < 1 % below 280 nm, ≈ 0.8 % above 4000 nm.
        assert!((0.007..0.010).contains(&above), "above 4000 nm: {above}");
        assert!((0.0..0.01).contains(&below), "below 280 nm: {below}");
        // Model scaling to I_ave = 1367.1 at 1 AU.
        let m = model_6km();
        assert!((m.extraterrestrial_band_1au() - band * 1367.1 / 1366.1).abs() < 1e-6);
    }

    #[test]
    fn rayleigh_airmass_and_aerosol_values() {
        // Rayleigh optical depth at 500 nm, sea level ≈ 0.1435 (Gueymard 2001).
        let t = rayleigh_optical_depth(0.5, 1.0);
        assert!((t - 0.14347).abs() < 2e-4, "{t}");
        assert!((rayleigh_optical_depth(0.5, 0.5) - 0.5 * t).abs() < 1e-15);
        // Airmass: 1 at zenith, ≈ 2 at 60° (Kasten–Young 1.9995), ≈ 38 at the horizon.
        use airmass_coefficients as ac;
        assert!((airmass_eq_2_42(0.0, &ac::RAYLEIGH) - 1.0).abs() < 1e-12);
        // Independent cross-check: Kasten & Young (1989) airmass, within 0.5 % to Z = 85°.
        for z in [10.0f64, 30.0, 60.0, 75.0, 85.0] {
            let ky = 1.0 / (z.to_radians().cos() + 0.50572 * (96.07995 - z).powf(-1.6364));
            let m = airmass_eq_2_42(z, &ac::RAYLEIGH);
            assert!((m / ky - 1.0).abs() < 0.005, "Z {z}: {m} vs {ky}");
        }
        let m90 = airmass_eq_2_42(90.0, &ac::RAYLEIGH);
        assert!((m90 - 38.09).abs() < 0.2, "{m90}");
        // Table 2.5 nodes and interpolation.
        assert_eq!(angstrom_exponents(AerosolType::Tropospheric, 50.0), (1.008, 2.379));
        assert_eq!(angstrom_exponents(AerosolType::Rural, 90.0), (0.844, 1.377));
        let (_, n) = angstrom_exponents(AerosolType::Tropospheric, 40.77);
        assert!((n - (2.389 + (2.379 - 2.389) * 40.77 / 50.0)).abs() < 1e-12);
        // eq 2.63 / 2.64.
        assert!((aerosol_od550_eq_2_63(6000.0) - (-3.2755f64 - 0.90468).exp()).abs() < 1e-12);
        let od = aerosol_optical_depth(500.0, 0.1, (1.0, 2.0));
        assert!((od - 0.121).abs() < 1e-12);
        assert!((aerosol_optical_depth(550.0, 0.1, (1.0, 2.0)) - 0.1).abs() < 1e-12);
    }

    fn midsummer_noon() -> (f64, f64) {
        let lat = 50.93f64.to_radians();
        let lon = (-1.40f64).to_radians();
        let jd0 = UtcDateTime::new(2026, 6, 21, 11, 0, 0.0).julian_date();
        let (mut best, mut jdb) = (f64::MIN, jd0);
        for m in 0..240 {
            let jd = jd0 + m as f64 / 1440.0;
            let p = sun_position_psa(jd, lat, lon, &PSA_2020);
            if p.elevation > best {
                best = p.elevation;
                jdb = jd;
            }
        }
        let z = sun_position_psa(jdb, lat, lon, &PSA_2020).zenith;
        (z, orbit::distance_factor(orbit::mean_anomaly_eq_2_38(jdb - JD_J2000), orbit::ECCENTRICITY))
    }

    #[test]
    fn midsummer_noon_at_6km_table_5_4() {
        let (z, df) = midsummer_noon();
        assert!((90.0 - z.to_degrees() - 62.51).abs() < 0.03);
        let r = model_6km().evaluate(z, df);
        // Table 5.4: direct 1163.25 W/m² (within 3 %).
        assert!((r.direct_normal / 1163.25 - 1.0).abs() < 0.03, "I_D {}", r.direct_normal);
        // Diffuse (Table 5.4: 26.34) and reflected (17.42): reported, not tuned;
        // here only physical bounds are asserted.
        assert!(r.diffuse > 10.0 && r.diffuse < 80.0, "I_S {}", r.diffuse);
        let ghi_top = r.extraterrestrial_band * z.cos();
        assert!(r.reflected > 0.0 && r.reflected < 0.2 * ghi_top, "I_R {}", r.reflected);
        // Direct + diffuse on the horizontal never exceeds the extraterrestrial.
        assert!(r.direct_normal * z.cos() + r.diffuse < ghi_top);
        // Albedo 0 → no reflected light; doubling albedo roughly doubles I_R.
        let p0 = ClearSkyParams { ground_albedo: 0.0, ..Default::default() };
        let r0 = ClearSkyModel::new(p0, 6000.0).evaluate(z, df);
        assert_eq!(r0.reflected, 0.0);
        assert_eq!(r0.direct_normal, r.direct_normal);
        let p4 = ClearSkyParams { ground_albedo: 0.4, ..Default::default() };
        let r4 = ClearSkyModel::new(p4, 6000.0).evaluate(z, df);
        assert!((r4.reflected / r.reflected - 2.0).abs() < 0.05);
    }

    /// The thesis' Table 5.4 I_R = 17.42 W/m² (I_D 1163.25, midsummer noon at 6 km) is far below
    /// albedo 0.2: the effective albedo that reproduces it is found by bisection (I_R grows
    /// monotonically with the albedo) and reported; the multiple ground–sky reflection's share of
    /// I_S is reported too (Table 5.4: I_S 26.34).
    #[test]
    fn effective_albedo_reproducing_table_5_4_reflected_irradiance() {
        let (z, df) = midsummer_noon();
        let at = |albedo: f64, multiple: bool| {
            ClearSkyModel::new(
                ClearSkyParams {
                    ground_albedo: albedo,
                    sky_ground_multiple_reflection: multiple,
                    ..Default::default()
                },
                6000.0,
            )
            .evaluate(z, df)
        };
        let (mut lo, mut hi) = (0.0, 0.2);
        assert!(at(hi, true).reflected > 17.42);
        for _ in 0..30 {
            let m = 0.5 * (lo + hi);
            if at(m, true).reflected < 17.42 {
                lo = m
            } else {
                hi = m
            }
        }
        let eff = 0.5 * (lo + hi);
        let r02 = at(0.2, true);
        let re = at(eff, true);
        let s_off = at(0.2, false).diffuse;
        let s_eff_off = at(eff, false).diffuse;
        eprintln!(
            "albedo 0.2: I_R {:.2}, I_S {:.2} (without ground-sky reflection {:.2}); effective albedo {:.4}: I_R {:.2}, I_S {:.2} (without {:.2})",
            r02.reflected, r02.diffuse, s_off, eff, re.reflected, re.diffuse, s_eff_off
        );
        assert!((re.reflected - 17.42).abs() < 1e-3);
        // Roughly ten times below 0.2 (I_R nearly linear in the albedo at these values).
        assert!(eff > 0.015 && eff < 0.03, "{eff}");
        assert!((eff / 0.2 - re.reflected / r02.reflected).abs() < 0.1 * eff / 0.2);
        // The switch only removes the ground–sky term from I_S: direct and I_R unchanged.
        let off = at(0.2, false);
        assert_eq!(off.direct_normal, r02.direct_normal);
        assert_eq!(off.reflected, r02.reflected);
        assert!(off.diffuse < r02.diffuse && off.diffuse > 0.7 * r02.diffuse);
    }

    #[test]
    fn direct_monotonic_in_altitude_and_elevation() {
        let (z, df) = midsummer_noon();
        let mut prev = 0.0;
        for h in [0.0, 1000.0, 3000.0, 6000.0, 9000.0, 11000.0] {
            let d = ClearSkyModel::new(ClearSkyParams::default(), h).evaluate(z, df).direct_normal;
            assert!(d > prev, "h {h}: {d} ≤ {prev}");
            prev = d;
        }
        let m = model_6km();
        let mut prev = 0.0;
        for el in (2..=90).step_by(4) {
            let d = m.evaluate((90.0 - el as f64).to_radians(), 1.0).direct_normal;
            assert!(d > prev, "elevation {el}: {d} ≤ {prev}");
            prev = d;
        }
        // From 6 km the beam still arrives 1° below the horizontal (horizon dip 2.49°), with no
        // diffuse or reflected light (their cos Z factor); zero past the dip; zero below the
        // horizontal with the thesis' eq 2.42 airmass. Exoatmospheric limit approached from above.
        let below = m.evaluate(91f64.to_radians(), 1.0);
        assert!(below.direct_normal > 0.0 && below.diffuse == 0.0 && below.reflected == 0.0, "{below:?}");
        assert!((m.zenith_limit_deg() - 92.487).abs() < 0.002);
        assert_eq!(m.evaluate((m.zenith_limit_deg() + 1e-6).to_radians(), 1.0).direct_normal, 0.0);
        let thesis = ClearSkyModel::new(ClearSkyParams { airmass: AirmassModel::Eq242, ..Default::default() }, 6000.0);
        assert_eq!(thesis.evaluate(91f64.to_radians(), 1.0).direct_normal, 0.0);
        assert!(prev < m.extraterrestrial_band_1au());
    }

    #[test]
    fn cached_matches_full_model() {
        let m = model_6km();
        let c = CachedClearSky::new(m, CachedClearSky::DEFAULT_STEP_DEG);
        let z0 = m.evaluate(0.0, 1.0);
        // 60 pseudo-random zeniths (incl. near 0° and 90°) — cheap in debug.
        let mut zs: Vec<f64> = (0..56).map(|k| (k as f64 * 1.597 + 0.123) % 89.0).collect();
        zs.extend([0.01, 0.26, 89.3, 89.97, 90.5, 91.3, 92.2, 92.45]);
        for zd in zs {
            let z = zd.to_radians();
            let f = m.evaluate(z, 1.0);
            let g = c.evaluate(z, 1.0);
            for (a, b, b0) in [
                (g.direct_normal, f.direct_normal, z0.direct_normal),
                (g.diffuse, f.diffuse, z0.diffuse),
                (g.reflected, f.reflected, z0.reflected),
            ] {
                assert!((a - b).abs() <= 1e-3 * b0, "Z {zd}: {a} vs {b}");
                if zd <= 89.0 {
                    assert!((a - b).abs() <= 1e-3 * b, "Z {zd}: {a} vs {b}");
                }
            }
        }
        // Distance scaling is exact.
        let a = c.evaluate(0.5, 1.0);
        let b = c.evaluate(0.5, 1.034);
        assert!((b.direct_normal - 1.034 * a.direct_normal).abs() < 1e-9);
        assert!(c.evaluate(1.6, 1.0).direct_normal > 0.0); // 91.67°: above the 6 km horizon
        assert_eq!(c.evaluate(1.62, 1.0).direct_normal, 0.0); // 92.82°: below it
    }
}
