//! Case generation: factor values, their full-factorial product and zipped groups, random and
//! Latin-hypercube draws, and the `Component.variable=value` settings of one case.

use super::spec::{DaySpec, Distribution, FactorSpec, StudySpec};
use anyhow::{anyhow, bail, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution as _;

/// One case of a study: its id (row), the value of every factor (in factor order, in the
/// factor's own units), and its seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub id: usize,
    pub values: Vec<f64>,
    pub seed: u64,
}

/// SplitMix64: a well-mixed 64-bit seed for each case from the study seed and the case id.
pub fn case_seed(study_seed: u64, id: usize) -> u64 {
    let mut z = study_seed.wrapping_add((id as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

pub fn is_leap(year: i32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

/// Month and day of day-of-year `n` (1-based) of `year`.
pub fn month_day(year: i32, n: u32) -> Result<(u32, u32)> {
    let lengths = [31, if is_leap(year) { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    let mut left = n;
    if n == 0 {
        bail!("day of year 0: days count from 1");
    }
    for (m, &len) in lengths.iter().enumerate() {
        if left <= len {
            return Ok((m as u32 + 1, left));
        }
        left -= len;
    }
    Err(anyhow!("day of year {n} is not in {year}"))
}

impl DaySpec {
    pub fn days(&self) -> Vec<u32> {
        if let Some(d) = &self.days {
            return d.clone();
        }
        let (a, b) = match self.range {
            Some([a, b]) => (a, b),
            None => (1, if is_leap(self.year) { 366 } else { 365 }),
        };
        (a..=b).collect()
    }
}

/// The listed values of a deterministic factor (`None` for a random or search factor).
pub fn listed_values(f: &FactorSpec) -> Result<Option<Vec<f64>>> {
    if let Some(v) = &f.values {
        return Ok(Some(v.clone()));
    }
    if let Some([a, b, h]) = f.range {
        if !(h != 0.0 && (b - a) / h >= 0.0) {
            bail!("factor `{}`: range [{a}, {b}, {h}] has no values", f.name);
        }
        let n = ((b - a) / h + 1e-9).floor() as usize;
        if n > 10_000_000 {
            bail!("factor `{}`: range has too many values", f.name);
        }
        // a + k h, not a running sum, so the values do not drift.
        return Ok(Some((0..=n).map(|k| a + k as f64 * h).collect()));
    }
    if let Some([a, b, n]) = f.linspace {
        let n = n as usize;
        if n == 0 {
            bail!("factor `{}`: linspace with 0 values", f.name);
        }
        if n == 1 {
            return Ok(Some(vec![a]));
        }
        return Ok(Some(
            (0..n).map(|k| if k == n - 1 { b } else { a + (b - a) * k as f64 / (n - 1) as f64 }).collect(),
        ));
    }
    if let Some(d) = &f.day_of_year {
        let days = d.days();
        for &n in &days {
            month_day(d.year, n).map_err(|e| anyhow!("factor `{}`: {e}", f.name))?;
        }
        return Ok(Some(days.into_iter().map(f64::from).collect()));
    }
    Ok(None)
}

/// Inverse of the standard normal CDF: Acklam's rational approximation (relative error
/// below 1.15e-9 over (0, 1)).
#[allow(clippy::excessive_precision)] // Acklam's published coefficients, as printed
pub fn inverse_normal_cdf(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383577518672690e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] =
        [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    let lo = 0.02425;
    if p < lo {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - lo {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    }
}

/// Complementary error function (Numerical Recipes' Chebyshev fit, relative error < 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

impl Distribution {
    pub fn check(&self, name: &str) -> Result<()> {
        let ok = match *self {
            Distribution::Uniform { low, high } => high > low,
            Distribution::Normal { std, .. } => std > 0.0,
            Distribution::Lognormal { sigma, .. } => sigma > 0.0,
            Distribution::Weibull { shape, scale } => shape > 0.0 && scale > 0.0,
        };
        if !ok {
            bail!("factor `{name}`: invalid distribution {self:?}");
        }
        Ok(())
    }

    /// The value at quantile `u` in (0, 1).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Uniform { low, high } => low + u * (high - low),
            Distribution::Normal { mean, std } => mean + std * inverse_normal_cdf(u),
            Distribution::Lognormal { mu, sigma } => (mu + sigma * inverse_normal_cdf(u)).exp(),
            Distribution::Weibull { shape, scale } => scale * (-(1.0 - u).ln()).powf(1.0 / shape),
        }
    }

    /// One independent draw.
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> f64 {
        match *self {
            Distribution::Uniform { low, high } => rng.gen_range(low..high),
            Distribution::Normal { mean, std } => rand_distr::Normal::new(mean, std).expect("checked").sample(rng),
            Distribution::Lognormal { mu, sigma } => {
                rand_distr::LogNormal::new(mu, sigma).expect("checked").sample(rng)
            }
            Distribution::Weibull { shape, scale } => {
                rand_distr::Weibull::new(scale, shape).expect("checked").sample(rng)
            }
        }
    }
}

/// `n` draws of each distribution: independent (`latin = false`) or a Latin hypercube (each
/// variable's `n` values fall one in each of `n` equal-probability strata, the strata paired at
/// random across variables). Result `[sample][variable]`; reproducible from `seed` on any machine
/// (ChaCha8).
pub fn draw_samples(dists: &[Distribution], n: usize, latin: bool, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if !latin {
        return (0..n).map(|_| dists.iter().map(|d| d.draw(&mut rng)).collect()).collect();
    }
    let mut out = vec![vec![0.0; dists.len()]; n];
    for (j, d) in dists.iter().enumerate() {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher-Yates with the seeded generator.
        for i in (1..n).rev() {
            let k = rng.gen_range(0..=i);
            strata.swap(i, k);
        }
        for (i, row) in out.iter_mut().enumerate() {
            let u: f64 = rng.gen::<f64>();
            // Keep u strictly inside (0, 1) so the quantile stays finite.
            let p = ((strata[i] as f64 + u) / n as f64).clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON);
            row[j] = d.quantile(p);
        }
    }
    out
}

/// All cases of an enumerated study (no search), in order: the listed factors' full-factorial
/// product (zipped groups vary together; the first factor varies slowest) and, inside each
/// combination, the random samples (the same draws for every combination).
pub fn generate(spec: &StudySpec) -> Result<Vec<Case>> {
    let nf = spec.factors.len();
    let mut lists: Vec<Option<Vec<f64>>> = Vec::with_capacity(nf);
    for f in &spec.factors {
        lists.push(listed_values(f)?);
    }
    // Axes: a zipped group or a single listed factor.
    let mut axes: Vec<Vec<usize>> = Vec::new();
    let mut in_axis = vec![false; nf];
    for (i, f) in spec.factors.iter().enumerate() {
        if in_axis[i] || lists[i].is_none() {
            continue;
        }
        let group: Vec<usize> = match spec.design.zip.iter().find(|g| g.contains(&f.name)) {
            Some(g) => g.iter().map(|n| spec.factors.iter().position(|f| &f.name == n).expect("checked")).collect(),
            None => vec![i],
        };
        let len = lists[group[0]].as_ref().map(|v| v.len());
        for &g in &group {
            match lists[g].as_ref() {
                None => bail!(
                    "design.zip: factor `{}` is not listed (values, range, linspace or day_of_year)",
                    spec.factors[g].name
                ),
                Some(v) if Some(v.len()) != len => bail!(
                    "design.zip: factors {} have different numbers of values",
                    group.iter().map(|&k| spec.factors[k].name.as_str()).collect::<Vec<_>>().join(", ")
                ),
                _ => {}
            }
            in_axis[g] = true;
        }
        axes.push(group);
    }
    let random: Vec<usize> = (0..nf).filter(|&i| spec.factors[i].distribution.is_some()).collect();
    let dists: Vec<Distribution> =
        random.iter().map(|&i| spec.factors[i].distribution.clone().expect("random")).collect();
    for (&i, d) in random.iter().zip(&dists) {
        d.check(&spec.factors[i].name)?;
    }
    let samples = if random.is_empty() {
        vec![vec![]]
    } else {
        let n = spec.design.samples.ok_or_else(|| anyhow!("random factors need design.samples"))?;
        let latin = match spec.design.sampling.as_deref() {
            None | Some("random") => false,
            Some("latin-hypercube") | Some("lhs") => true,
            Some(o) => bail!("design.sampling `{o}`: random or latin-hypercube"),
        };
        draw_samples(&dists, n, latin, spec.design.seed)
    };
    let sizes: Vec<usize> = axes.iter().map(|a| lists[a[0]].as_ref().expect("listed").len()).collect();
    let combos: usize = sizes.iter().product();
    let total = combos.checked_mul(samples.len()).ok_or_else(|| anyhow!("too many cases"))?;
    if total > 50_000_000 {
        bail!("{total} cases: too many");
    }
    let mut cases = Vec::with_capacity(total);
    let mut idx = vec![0usize; axes.len()];
    for _ in 0..combos {
        for s in &samples {
            let mut values = vec![f64::NAN; nf];
            for (a, axis) in axes.iter().enumerate() {
                for &f in axis {
                    values[f] = lists[f].as_ref().expect("listed")[idx[a]];
                }
            }
            for (k, &f) in random.iter().enumerate() {
                values[f] = s[k];
            }
            let id = cases.len();
            cases.push(Case { id, values, seed: case_seed(spec.design.seed, id) });
        }
        // Odometer, last axis fastest.
        for a in (0..axes.len()).rev() {
            idx[a] += 1;
            if idx[a] < sizes[a] {
                break;
            }
            idx[a] = 0;
        }
    }
    Ok(cases)
}

/// A number as a parameter value: integral values without a decimal point (so that Integer
/// variables accept them), others in shortest round-trip form.
pub fn format_value(x: f64) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x:?}")
    }
}

fn toml_value(v: &toml::Value) -> Result<String> {
    Ok(match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) => format_value(*x),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        o => bail!("parameter value {o}: a number, boolean or string"),
    })
}

/// The `Component.variable=value` settings of a case: the fixed parameters, then each factor,
/// then the case seed if the design names a seed parameter.
pub fn case_sets(spec: &StudySpec, values: &[f64], seed: u64) -> Result<Vec<String>> {
    let mut sets = Vec::new();
    for (k, v) in &spec.parameters {
        sets.push(format!("{k}={}", toml_value(v)?));
    }
    for (f, &x) in spec.factors.iter().zip(values) {
        if let Some(d) = &f.day_of_year {
            let (m, day) = month_day(d.year, x as u32)?;
            let c = &d.component;
            sets.push(format!("{c}.start_year={}", d.year));
            sets.push(format!("{c}.start_month={m}"));
            sets.push(format!("{c}.start_day={day}"));
            sets.push(format!("{c}.start_hour=0"));
            sets.push(format!("{c}.start_minute=0"));
            sets.push(format!("{c}.start_second=0"));
            continue;
        }
        let targets = f.set.as_ref().map(|s| s.to_vec()).unwrap_or_else(|| vec![f.name.clone()]);
        let y = x * f.scale + f.offset;
        for t in targets {
            sets.push(format!("{t}={}", format_value(y)));
        }
    }
    if let Some(p) = &spec.design.seed_parameter {
        // Integer parameters take 31 bits.
        sets.push(format!("{p}={}", seed & 0x7fff_ffff));
    }
    Ok(sets)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> StudySpec {
        StudySpec::from_str(&format!("[system]\npath = \"x.ssd\"\nstep = 1.0\n{text}"), std::path::Path::new("."))
            .unwrap()
    }

    fn normal_cdf(x: f64) -> f64 {
        0.5 * erfc(-x / std::f64::consts::SQRT_2)
    }

    #[test]
    fn inverse_normal_matches_known_quantiles() {
        // Φ⁻¹(0.975) = 1.959963984540054 (standard tables), Φ⁻¹(0.5) = 0, symmetry.
        assert!((inverse_normal_cdf(0.975) - 1.959963984540054).abs() < 1.15e-9 * 1.96);
        assert!(inverse_normal_cdf(0.5).abs() < 1e-12);
        for p in [1e-10, 1e-4, 0.01, 0.2, 0.7, 0.99, 1.0 - 1e-7] {
            assert!(
                (inverse_normal_cdf(p) + inverse_normal_cdf(1.0 - p)).abs()
                    < 1e-6 * inverse_normal_cdf(p).abs().max(1.0),
                "{p}"
            );
            // erfc's own relative error is 1.2e-7.
            assert!((normal_cdf(inverse_normal_cdf(p)) - p).abs() < 2e-7 * p.min(1.0 - p) + 1e-15, "{p}");
        }
    }

    #[test]
    fn full_factorial_with_zipped_group_and_ranges() {
        let s = spec(
            r#"
[[factor]]
name = "A.a"
values = [1, 2]
[[factor]]
name = "B.b"
range = [0.0, 0.3, 0.1]
[[factor]]
name = "C.c"
linspace = [10, 20, 4]
[design]
zip = [["B.b", "C.c"]]
"#,
        );
        let c = generate(&s).unwrap();
        // 2 values of a × 4 zipped (b, c) pairs; a varies slowest.
        assert_eq!(c.len(), 8);
        assert_eq!(c[0].values, vec![1.0, 0.0, 10.0]);
        assert_eq!(c[3].values[0], 1.0);
        assert!((c[3].values[1] - 0.3).abs() < 1e-15);
        assert_eq!(c[3].values[2], 20.0);
        assert_eq!(c[4].values[0], 2.0);
        assert_eq!(c.iter().map(|c| c.id).collect::<Vec<_>>(), (0..8).collect::<Vec<_>>());
        let ids: std::collections::HashSet<u64> = c.iter().map(|c| c.seed).collect();
        assert_eq!(ids.len(), 8, "distinct case seeds");
    }

    #[test]
    fn latin_hypercube_puts_one_sample_in_each_stratum() {
        let dists = [
            Distribution::Uniform { low: 2.0, high: 5.0 },
            Distribution::Normal { mean: 1.0, std: 0.5 },
            Distribution::Weibull { shape: 2.0, scale: 3.0 },
            Distribution::Lognormal { mu: 0.0, sigma: 0.25 },
        ];
        let n = 200;
        let s = draw_samples(&dists, n, true, 7);
        let cdfs: [&dyn Fn(f64) -> f64; 4] =
            [&|x| (x - 2.0) / 3.0, &|x| normal_cdf((x - 1.0) / 0.5), &|x| 1.0 - (-(x / 3.0f64).powi(2)).exp(), &|x| {
                normal_cdf(x.ln() / 0.25)
            }];
        for (j, cdf) in cdfs.iter().enumerate() {
            let mut strata: Vec<usize> = s.iter().map(|r| ((cdf(r[j]) * n as f64) as usize).min(n - 1)).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "variable {j}");
        }
        // Seeded: the same seed gives the same draws, another seed others.
        assert_eq!(s, draw_samples(&dists, n, true, 7));
        assert_ne!(s, draw_samples(&dists, n, true, 8));
    }

    #[test]
    fn random_draws_are_reproducible_and_have_the_right_moments() {
        let d = [Distribution::Normal { mean: 3.0, std: 2.0 }, Distribution::Weibull { shape: 1.0, scale: 4.0 }];
        let n = 20_000;
        let s = draw_samples(&d, n, false, 1);
        assert_eq!(s, draw_samples(&d, n, false, 1));
        let mean = |j: usize| s.iter().map(|r| r[j]).sum::<f64>() / n as f64;
        // 4 standard errors: normal σ/√n, Weibull(k = 1) is exponential with mean = sd = scale.
        assert!((mean(0) - 3.0).abs() < 4.0 * 2.0 / (n as f64).sqrt(), "{}", mean(0));
        assert!((mean(1) - 4.0).abs() < 4.0 * 4.0 / (n as f64).sqrt(), "{}", mean(1));
    }

    #[test]
    fn random_factors_cross_listed_ones_with_common_draws() {
        let s = spec(
            r#"
[[factor]]
name = "A.a"
values = [1, 2, 3]
[[factor]]
name = "G.g"
distribution = { kind = "uniform", low = 0.0, high = 1.0 }
[design]
samples = 4
sampling = "latin-hypercube"
seed = 11
"#,
        );
        let c = generate(&s).unwrap();
        assert_eq!(c.len(), 12);
        for k in 0..4 {
            assert_eq!(c[k].values[1], c[4 + k].values[1]);
            assert_eq!(c[k].values[1], c[8 + k].values[1]);
        }
        assert_eq!(c, generate(&s).unwrap());
    }

    #[test]
    fn day_of_year_sets_the_atmosphere_date() {
        assert_eq!(month_day(2026, 1).unwrap(), (1, 1));
        assert_eq!(month_day(2026, 172).unwrap(), (6, 21));
        assert_eq!(month_day(2026, 365).unwrap(), (12, 31));
        assert!(month_day(2026, 366).is_err());
        assert_eq!(month_day(2024, 366).unwrap(), (12, 31));
        let s = spec(
            r#"
[parameters]
"Tracking.axis_mode" = 1
[[factor]]
name = "day"
day_of_year = { year = 2026, range = [171, 173] }
[[factor]]
name = "error_deg"
set = ["Tracking.pointing_error_offset", "Other.x"]
scale = 0.5
values = [2.0]
"#,
        );
        let c = generate(&s).unwrap();
        assert_eq!(c.len(), 3);
        let sets = case_sets(&s, &c[1].values, c[1].seed).unwrap();
        assert_eq!(
            sets,
            vec![
                "Tracking.axis_mode=1",
                "Atmosphere.start_year=2026",
                "Atmosphere.start_month=6",
                "Atmosphere.start_day=21",
                "Atmosphere.start_hour=0",
                "Atmosphere.start_minute=0",
                "Atmosphere.start_second=0",
                "Tracking.pointing_error_offset=1",
                "Other.x=1",
            ]
        );
        assert_eq!(format_value(0.1), "0.1");
    }

    #[test]
    fn bad_study_files_are_rejected_with_the_reason() {
        let bad = |t: &str| {
            StudySpec::from_str(&format!("[system]\npath = \"x.ssd\"\nstep = 1.0\n{t}"), std::path::Path::new("."))
                .unwrap_err()
                .to_string()
        };
        assert!(bad("[[factor]]\nname = \"A.a\"\nvalues = [1]\nrange = [0, 1, 1]").contains("exactly one"));
        assert!(bad("[[factor]]\nname = \"a\"\nvalues = [1]").contains("which variable"));
        assert!(bad("[design]\nzip = [[\"nope\"]]").contains("nope"));
        assert!(bad("[metrics]\nm = \"max(A.x)\"\n[search]\nmethod = \"pattern\"\nmetric = \"m\"").contains("bounds"));
        let s = spec("[[factor]]\nname = \"G.g\"\ndistribution = { kind = \"normal\", mean = 0.0, std = -1.0 }\n[design]\nsamples = 3");
        assert!(generate(&s).unwrap_err().to_string().contains("invalid distribution"));
    }
}
