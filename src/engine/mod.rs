//! A crank-angle-resolved reciprocating four-stroke engine: `n` equal cylinders in line on one
//! crank, the torque they deliver to the flywheel from the gas pressure on the pistons through
//! the slider-crank, the inertia of the reciprocating masses and friction.
//!
//! Angles are crank angles in radians; cylinder `i` is at its firing top dead centre (TDC) at
//! crank angle [`Engine::firing_angles`]`[i]`, the first cylinder of the firing order at 0. Its
//! local angle `phi` (from its firing TDC) runs over the cycle of `4 pi`: the closed part from
//! the bottom dead centre (BDC) of compression (`-pi`) to the BDC of expansion (`pi`), exhaust
//! at the exhaust pressure to `2 pi`, intake at the intake pressure to `3 pi`.
//!
//! The pressure of the closed part follows the first law for a single zone of constant
//! `gamma`, `dp/dphi = -gamma p/V dV/dphi + (gamma - 1)/V dQ/dphi`, from the intake pressure at
//! BDC, with the heat release of a Wiebe function. Integrated, `p V^gamma = p0 V0^gamma +
//! (gamma - 1) int V^(gamma-1) dQ`: with the heat per cycle proportional to the trapped charge
//! (the intake pressure), the whole closed-part pressure is the intake pressure times a curve of
//! the geometry and the combustion alone, computed once ([`Engine::new`]) on a grid of
//! [`GRID_DEG`] by Gauss-Legendre quadrature and read between the nodes by cubic Hermite
//! interpolation with the first law's slope: a throttle is one multiplication, and the torque
//! at any crank angle costs `n` square roots and interpolations.

use crate::model::Model;
use std::f64::consts::PI;

/// An engine file that cannot be read or does not describe a valid engine.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The file (or the pressure trace it names) could not be read.
    #[error("{file}: cannot read: {cause}")]
    Io {
        /// The file.
        file: String,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// Not valid TOML/JSON, or a wrong top-level key.
    #[error("{file}: {message}")]
    Syntax {
        /// Engine file.
        file: String,
        /// Parser message.
        message: String,
    },
    /// `format` missing or not `engine-model/1`.
    #[error("{file}: field 'format': expected \"engine-model/1\", found \"{found}\"")]
    Format {
        /// Engine file.
        file: String,
        /// What was found (empty when missing).
        found: String,
    },
    /// A field of a section is missing, unknown, of the wrong type or out of range.
    #[error("{file}: [{section}]: {message}")]
    Field {
        /// Engine file (or pressure trace).
        file: String,
        /// Section (`geometry`, `gas`, `combustion`, `friction`, `pressure_trace`).
        section: &'static str,
        /// What is wrong, with the field name.
        message: String,
    },
}

/// Grid of the closed part's pressure curve, degrees of crank angle.
pub const GRID_DEG: f64 = 0.1;
/// The smooth sign of the friction torque: `tanh(omega / FRICTION_SMOOTHING_SPEED)`, rad/s.
pub const FRICTION_SMOOTHING_SPEED: f64 = 1.0;

/// Slider-crank geometry, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Number of cylinders, in line on one crank.
    pub cylinders: usize,
    /// Bore, m.
    pub bore: f64,
    /// Stroke, m (crank radius `stroke / 2`).
    pub stroke: f64,
    /// Connecting rod length, centre to centre, m.
    pub conrod: f64,
    /// Compression ratio `(V_d + V_c) / V_c`.
    pub compression_ratio: f64,
    /// Reciprocating mass per cylinder (piston, pin, rings and a share of the rod), kg.
    pub reciprocating_mass: f64,
    /// Cylinder numbers (1-based) in firing order.
    pub firing_order: Vec<usize>,
}

/// Piston travel from TDC and its derivatives by the crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Travel {
    /// `s`, m.
    pub s: f64,
    /// `ds/dphi`, m/rad.
    pub ds: f64,
    /// `d2s/dphi2`, m/rad².
    pub d2s: f64,
    /// `d3s/dphi3`, m/rad³.
    pub d3s: f64,
}

impl Geometry {
    /// Crank radius `r = stroke / 2`, m.
    pub fn crank_radius(&self) -> f64 {
        0.5 * self.stroke
    }

    /// `lambda = r / l`.
    pub fn lambda(&self) -> f64 {
        self.crank_radius() / self.conrod
    }

    /// Piston area `pi bore² / 4`, m².
    pub fn piston_area(&self) -> f64 {
        0.25 * PI * self.bore * self.bore
    }

    /// Displacement of one cylinder, m³.
    pub fn cylinder_displacement(&self) -> f64 {
        self.piston_area() * self.stroke
    }

    /// Displacement of the engine, m³.
    pub fn displacement(&self) -> f64 {
        self.cylinders as f64 * self.cylinder_displacement()
    }

    /// Clearance volume `V_d / (CR - 1)`, m³.
    pub fn clearance_volume(&self) -> f64 {
        self.cylinder_displacement() / (self.compression_ratio - 1.0)
    }

    /// Cylinder volume `V_c + A s` and `dV/dphi` at local angle `phi`.
    pub fn volume(&self, phi: f64) -> (f64, f64) {
        let t = self.travel(phi);
        let a = self.piston_area();
        (self.clearance_volume() + a * t.s, a * t.ds)
    }

    /// Exact piston travel `s = r (1 - cos phi) + l - sqrt(l² - r² sin² phi)` and its first
    /// three derivatives (with `g = r² sin 2phi / 2`, `w = sqrt(l² - r² sin² phi)`:
    /// `s' = r sin phi + g/w`, `s'' = r cos phi + r² cos 2phi / w + g²/w³`,
    /// `s''' = -r sin phi - 4g/w + 3 g g'/w³ + 3 g³/w⁵`).
    pub fn travel(&self, phi: f64) -> Travel {
        let (sin, cos) = phi.sin_cos();
        self.travel_at(sin, cos)
    }

    /// [`Geometry::travel`] at the angle whose sine and cosine are given.
    pub fn travel_at(&self, sin: f64, cos: f64) -> Travel {
        let (r, l) = (self.crank_radius(), self.conrod);
        let (sin2, cos2) = (2.0 * sin * cos, cos * cos - sin * sin);
        let w = (l * l - r * r * sin * sin).sqrt();
        let g = 0.5 * r * r * sin2;
        let dg = r * r * cos2;
        let (w3, w5) = (w * w * w, w * w * w * w * w);
        Travel {
            s: r * (1.0 - cos) + l - w,
            ds: r * sin + g / w,
            d2s: r * cos + dg / w + g * g / w3,
            d3s: -r * sin - 4.0 * g / w + 3.0 * g * dg / w3 + 3.0 * g * g * g / w5,
        }
    }
}

/// Gas properties and the manifold pressures, Pa.
#[derive(Debug, Clone, PartialEq)]
pub struct Gas {
    /// Ratio of specific heats of the single zone.
    pub gamma: f64,
    /// Intake pressure at throttle 0 (idle), Pa.
    pub intake_pressure_idle: f64,
    /// Intake pressure at throttle 1 (full load), Pa.
    pub intake_pressure_full: f64,
    /// Exhaust pressure, Pa.
    pub exhaust_pressure: f64,
    /// Crankcase pressure (under the pistons), Pa.
    pub crankcase_pressure: f64,
}

/// Heat release by a Wiebe function `x = 1 - exp(-a ((phi - phi_0) / Delta)^(m + 1))`.
#[derive(Debug, Clone, PartialEq)]
pub struct Combustion {
    /// Start `phi_0`, degrees from firing TDC (negative before it).
    pub start_deg: f64,
    /// Duration `Delta`, degrees.
    pub duration_deg: f64,
    /// Wiebe efficiency parameter `a`.
    pub wiebe_a: f64,
    /// Wiebe form factor `m`.
    pub wiebe_m: f64,
    /// Heat released per cylinder and cycle at the full-load intake pressure, J (the heat is
    /// proportional to the intake pressure).
    pub heat_per_cycle_full: f64,
}

impl Combustion {
    /// Burnt fraction `x` and `dx/dphi` at local angle `phi` (rad).
    pub fn burnt(&self, phi: f64) -> (f64, f64) {
        let delta = self.duration_deg.to_radians();
        let y = (phi - self.start_deg.to_radians()) / delta;
        if y <= 0.0 {
            return (0.0, 0.0);
        }
        let (a, m) = (self.wiebe_a, self.wiebe_m);
        let e = (-a * y.powf(m + 1.0)).exp();
        (1.0 - e, a * (m + 1.0) / delta * y.powf(m) * e)
    }
}

/// Chen-Flynn friction mean effective pressure `a + b p_max + c c_m + d c_m²` (`p_max` the
/// peak cylinder pressure, `c_m` the mean piston speed).
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    /// Constant term, Pa.
    pub a: f64,
    /// Factor of the peak pressure.
    pub b: f64,
    /// Factor of the mean piston speed, Pa·s/m.
    pub c: f64,
    /// Factor of its square, Pa·s²/m².
    pub d: f64,
}

/// A measured pressure trace of the cycle: local angle (degrees from firing TDC, ascending,
/// within [0, 720)) and pressure (Pa); read periodically by cubic Hermite interpolation with
/// centred-difference slopes, for every cylinder, at every throttle.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureTrace {
    /// Angles, degrees.
    pub angle_deg: Vec<f64>,
    /// Pressures, Pa.
    pub pressure: Vec<f64>,
}

/// Everything that defines an engine.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSpec {
    /// Name.
    pub name: String,
    /// Slider-crank geometry.
    pub geometry: Geometry,
    /// Gas and pressures.
    pub gas: Gas,
    /// Heat release.
    pub combustion: Combustion,
    /// Friction.
    pub friction: Friction,
    /// A measured trace that replaces the pressure model of a fired cycle.
    pub pressure_trace: Option<PressureTrace>,
}

/// The closed part's pressure over the intake pressure, on a uniform grid from `-pi` to `pi`,
/// with its slope by the first law.
#[derive(Debug, Clone)]
struct ClosedCurve {
    step: f64,
    ratio: Vec<f64>,
    slope: Vec<f64>,
    /// The largest ratio (on the grid).
    peak: f64,
}

/// Five-point Gauss-Legendre nodes and weights on [-1, 1].
const GAUSS: [(f64, f64); 5] = [
    (0.0, 128.0 / 225.0),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_47),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_47),
    (0.906_179_845_938_664, 0.236_926_885_056_189_08),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_08),
];

impl ClosedCurve {
    /// `p/p_in` with heat `q` (J per Pa of intake pressure) released, or none.
    fn new(geometry: &Geometry, gamma: f64, combustion: Option<(&Combustion, f64)>) -> Self {
        let intervals = (360.0 / GRID_DEG).round() as usize;
        let step = 2.0 * PI / intervals as f64;
        let phi = |k: usize| -PI + k as f64 * step;
        let (v0, _) = geometry.volume(-PI);
        let heat_rate = |x: f64| combustion.map_or(0.0, |(c, q)| q * c.burnt(x).1);
        let integrand = |x: f64| geometry.volume(x).0.powf(gamma - 1.0) * heat_rate(x);
        let start = combustion.map_or(f64::INFINITY, |(c, _)| c.start_deg.to_radians());
        let mut ratio = Vec::with_capacity(intervals + 1);
        let mut slope = Vec::with_capacity(intervals + 1);
        let mut integral = 0.0;
        for k in 0..=intervals {
            if k > 0 {
                // The heat release starts with a kink: integrate from it, not across it.
                let (a, b) = (phi(k - 1).max(start), phi(k));
                if b > a {
                    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                    integral += half
                        * GAUSS
                            .iter()
                            .map(|&(x, w)| w * integrand(mid + half * x))
                            .sum::<f64>();
                }
            }
            let x = phi(k);
            let (v, dv) = geometry.volume(x);
            let p = (v0.powf(gamma) + (gamma - 1.0) * integral) / v.powf(gamma);
            ratio.push(p);
            slope.push(-gamma * p * dv / v + (gamma - 1.0) * heat_rate(x) / v);
        }
        let peak = ratio.iter().copied().fold(0.0, f64::max);
        ClosedCurve {
            step,
            ratio,
            slope,
            peak,
        }
    }

    /// `p/p_in` and its slope at `phi` in [-pi, pi].
    fn at(&self, phi: f64) -> (f64, f64) {
        let u = (phi + PI) / self.step;
        let last = self.ratio.len() - 2;
        let k = (u.floor().max(0.0) as usize).min(last);
        hermite(
            u - k as f64,
            self.step,
            (self.ratio[k], self.slope[k]),
            (self.ratio[k + 1], self.slope[k + 1]),
        )
    }
}

/// Cubic Hermite interpolation at `t` in [0, 1] of an interval of length `h` between (value,
/// slope) pairs: the value and the slope by the angle.
fn hermite(t: f64, h: f64, (p0, m0): (f64, f64), (p1, m1): (f64, f64)) -> (f64, f64) {
    let (t2, t3) = (t * t, t * t * t);
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * h * m0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * h * m1;
    let slope = (6.0 * t2 - 6.0 * t) * p0 / h
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * p1 / h
        + (3.0 * t2 - 2.0 * t) * m1;
    (value, slope)
}

/// A pressure trace ready for periodic interpolation (radians, slopes by centred differences).
#[derive(Debug, Clone)]
struct TraceCurve {
    angle: Vec<f64>,
    pressure: Vec<f64>,
    slope: Vec<f64>,
    /// The largest sample.
    peak: f64,
}

impl TraceCurve {
    fn new(trace: &PressureTrace) -> Self {
        let angle: Vec<f64> = trace.angle_deg.iter().map(|a| a.to_radians()).collect();
        let n = angle.len();
        let cycle = 4.0 * PI;
        let slope = (0..n)
            .map(|k| {
                let (prev, next) = ((k + n - 1) % n, (k + 1) % n);
                let mut span = angle[next] - angle[prev];
                if span <= 0.0 {
                    span += cycle;
                }
                (trace.pressure[next] - trace.pressure[prev]) / span
            })
            .collect();
        TraceCurve {
            angle,
            pressure: trace.pressure.clone(),
            slope,
            peak: trace.pressure.iter().copied().fold(0.0, f64::max),
        }
    }

    /// Pressure and slope at local angle `phi` in [0, 4 pi).
    fn at(&self, phi: f64) -> (f64, f64) {
        let n = self.angle.len();
        let cycle = 4.0 * PI;
        // The interval [angle[k], angle[k + 1]) holding phi, cyclically.
        let k = match self.angle.partition_point(|&a| a <= phi) {
            0 => n - 1,
            j => j - 1,
        };
        let next = (k + 1) % n;
        let mut h = self.angle[next] - self.angle[k];
        let mut from = phi - self.angle[k];
        if h <= 0.0 {
            h += cycle;
        }
        if from < 0.0 {
            from += cycle;
        }
        hermite(
            from / h,
            h,
            (self.pressure[k], self.slope[k]),
            (self.pressure[next], self.slope[next]),
        )
    }
}

/// The state of the cycle that a throttle setting fixes: computed once per throttle
/// ([`Engine::operating_point`]), then used at every crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Throttle in [0, 1].
    pub throttle: f64,
    /// Whether the cylinders fire (false: motored).
    pub fired: bool,
    /// Intake pressure, Pa.
    pub intake_pressure: f64,
    /// Peak cylinder pressure of the cycle, Pa.
    pub peak_pressure: f64,
    /// Heat released per cylinder and cycle, J (zero when motored or given by a trace).
    pub heat_per_cycle: f64,
}

/// The torque on the crank at one crank angle and speed, N·m, with its parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineTorque {
    /// Gas torque `sum (p_i - p_crankcase) A s'(phi_i)`.
    pub gas: f64,
    /// Inertia torque of the reciprocating masses `-m omega² sum s''(phi_i) s'(phi_i)`.
    pub inertia: f64,
    /// Friction torque, opposing rotation.
    pub friction: f64,
    /// Their sum.
    pub total: f64,
    /// `d total / d crank angle` at constant speed, N·m/rad.
    pub by_angle: f64,
    /// `d total / d speed` at constant crank angle, N·m·s/rad.
    pub by_speed: f64,
}

/// An engine ready to evaluate: the spec and its precomputed pressure curves.
#[derive(Debug, Clone)]
pub struct Engine {
    spec: EngineSpec,
    firing: Vec<f64>,
    /// Sine and cosine of each firing angle: a cylinder's travel is read at `theta - fire`
    /// from one sine and cosine of `theta`.
    firing_sin_cos: Vec<(f64, f64)>,
    fired: ClosedCurve,
    motored: ClosedCurve,
    trace: Option<TraceCurve>,
}

impl Engine {
    /// Precomputes the pressure curves of `spec` (which [`crate::io::EngineFile`] has
    /// validated).
    pub fn new(spec: EngineSpec) -> Self {
        let g = &spec.geometry;
        let n = g.cylinders;
        let mut firing = vec![0.0; n];
        for (j, &cylinder) in g.firing_order.iter().enumerate() {
            firing[cylinder - 1] = 4.0 * PI * j as f64 / n as f64;
        }
        let heat_per_pascal = spec.combustion.heat_per_cycle_full / spec.gas.intake_pressure_full;
        let fired = ClosedCurve::new(g, spec.gas.gamma, Some((&spec.combustion, heat_per_pascal)));
        let motored = ClosedCurve::new(g, spec.gas.gamma, None);
        let trace = spec.pressure_trace.as_ref().map(TraceCurve::new);
        Engine {
            spec,
            firing_sin_cos: firing.iter().map(|f| f.sin_cos()).collect(),
            firing,
            fired,
            motored,
            trace,
        }
    }

    /// The engine's definition.
    pub fn spec(&self) -> &EngineSpec {
        &self.spec
    }

    /// Crank angle of each cylinder's firing TDC (cylinders 1..n), rad in [0, 4 pi).
    pub fn firing_angles(&self) -> &[f64] {
        &self.firing
    }

    /// The mean inertia of the reciprocating masses about the crank, `m sum mean(s'²)` over a
    /// revolution, kg·m² (by the trapezoidal rule on 3600 points, exact for this smooth
    /// periodic integrand to rounding). The inertia torque leaves out the term in the crank's
    /// angular acceleration; this mean belongs to the input node's inertia instead.
    pub fn mean_reciprocating_inertia(&self) -> f64 {
        let g = &self.spec.geometry;
        let points = 3600;
        let mean = (0..points)
            .map(|k| g.travel(2.0 * PI * k as f64 / points as f64).ds.powi(2))
            .sum::<f64>()
            / points as f64;
        g.cylinders as f64 * g.reciprocating_mass * mean
    }

    /// Adds [`Engine::mean_reciprocating_inertia`] to the inertia of `model`'s input node,
    /// the node the engine drives.
    pub fn add_reciprocating_inertia(&self, model: &mut Model) {
        let node = &mut model.nodes[model.input];
        node.inertia = Some(node.inertia.unwrap_or(0.0) + self.mean_reciprocating_inertia());
    }

    /// The operating point of a throttle in [0, 1] (outside it, clamped), fired or motored.
    pub fn operating_point(&self, throttle: f64, fired: bool) -> OperatingPoint {
        let gas = &self.spec.gas;
        let throttle = throttle.clamp(0.0, 1.0);
        let intake = gas.intake_pressure_idle
            + throttle * (gas.intake_pressure_full - gas.intake_pressure_idle);
        let (peak, heat) = match (&self.trace, fired) {
            (Some(trace), true) => (trace.peak, 0.0),
            (None, true) => (
                intake * self.fired.peak,
                self.spec.combustion.heat_per_cycle_full * intake / gas.intake_pressure_full,
            ),
            (_, false) => (intake * self.motored.peak, 0.0),
        };
        OperatingPoint {
            throttle,
            fired,
            intake_pressure: intake,
            peak_pressure: peak.max(gas.exhaust_pressure).max(intake),
            heat_per_cycle: heat,
        }
    }

    /// A bound of the gas torque at the operating point, N·m: every cylinder at its peak
    /// pressure on the longest lever `r (1 + lambda)` (the scale of a torque's tolerance).
    pub fn torque_scale(&self, point: &OperatingPoint) -> f64 {
        let g = &self.spec.geometry;
        let lever = g.crank_radius() * (1.0 + g.lambda());
        g.cylinders as f64
            * (point.peak_pressure - self.spec.gas.crankcase_pressure).abs()
            * g.piston_area()
            * lever
    }

    /// Pressure in cylinder `cylinder` (0-based) and its slope by the crank angle, at crank
    /// angle `theta`: Pa and Pa/rad.
    pub fn cylinder_pressure(
        &self,
        point: &OperatingPoint,
        cylinder: usize,
        theta: f64,
    ) -> (f64, f64) {
        let phi = (theta - self.firing[cylinder]).rem_euclid(4.0 * PI);
        self.pressure_at(point, phi)
    }

    /// Pressure and slope at local angle `phi` in [0, 4 pi).
    fn pressure_at(&self, point: &OperatingPoint, phi: f64) -> (f64, f64) {
        if let (Some(trace), true) = (&self.trace, point.fired) {
            return trace.at(phi);
        }
        let curve = if point.fired {
            &self.fired
        } else {
            &self.motored
        };
        if phi <= PI {
            let (p, dp) = curve.at(phi);
            (point.intake_pressure * p, point.intake_pressure * dp)
        } else if phi <= 2.0 * PI {
            (self.spec.gas.exhaust_pressure, 0.0)
        } else if phi < 3.0 * PI {
            (point.intake_pressure, 0.0)
        } else {
            let (p, dp) = curve.at(phi - 4.0 * PI);
            (point.intake_pressure * p, point.intake_pressure * dp)
        }
    }

    /// Friction mean effective pressure at the operating point and speed (rad/s), Pa, and its
    /// derivative by the speed.
    pub fn friction_mean_pressure(&self, point: &OperatingPoint, speed: f64) -> (f64, f64) {
        let f = &self.spec.friction;
        let per_speed = self.spec.geometry.stroke / PI; // c_m = stroke |omega| / pi
        let cm = per_speed * speed.abs();
        let fmep = f.a + f.b * point.peak_pressure + f.c * cm + f.d * cm * cm;
        (fmep, (f.c + 2.0 * f.d * cm) * per_speed * speed.signum())
    }

    /// The torque on the crank at crank angle `theta` (rad) and speed `speed` (rad/s).
    pub fn torque(&self, point: &OperatingPoint, theta: f64, speed: f64) -> EngineTorque {
        let g = &self.spec.geometry;
        let area = g.piston_area();
        let m = g.reciprocating_mass;
        let crankcase = self.spec.gas.crankcase_pressure;
        let (mut gas, mut gas_by_angle) = (0.0, 0.0);
        let (mut kinematic, mut kinematic_by_angle) = (0.0, 0.0);
        let (sin, cos) = theta.sin_cos();
        for (&fire, &(sin_f, cos_f)) in self.firing.iter().zip(&self.firing_sin_cos) {
            let phi = (theta - fire).rem_euclid(4.0 * PI);
            let (p, dp) = self.pressure_at(point, phi);
            let t = g.travel_at(sin * cos_f - cos * sin_f, cos * cos_f + sin * sin_f);
            gas += (p - crankcase) * area * t.ds;
            gas_by_angle += area * (dp * t.ds + (p - crankcase) * t.d2s);
            kinematic += t.d2s * t.ds;
            kinematic_by_angle += t.d3s * t.ds + t.d2s * t.d2s;
        }
        let w2 = speed * speed;
        let inertia = -m * w2 * kinematic;
        let (fmep, fmep_by_speed) = self.friction_mean_pressure(point, speed);
        let per_pressure = g.displacement() / (4.0 * PI);
        let sign = (speed / FRICTION_SMOOTHING_SPEED).tanh();
        let sign_by_speed = (1.0 - sign * sign) / FRICTION_SMOOTHING_SPEED;
        let friction = -fmep * per_pressure * sign;
        EngineTorque {
            gas,
            inertia,
            friction,
            total: gas + inertia + friction,
            by_angle: gas_by_angle - m * w2 * kinematic_by_angle,
            by_speed: -2.0 * m * speed * kinematic
                - per_pressure * (fmep_by_speed * sign + fmep * sign_by_speed),
        }
    }
}

/// One cycle (720°) of an operating point at a constant speed, sampled.
#[derive(Debug, Clone)]
pub struct Cycle {
    /// Crank angles, degrees, from 0 in steps of the resolution.
    pub crank_angle_deg: Vec<f64>,
    /// Pressure per cylinder (1..n) at each angle, Pa.
    pub cylinder_pressure: Vec<Vec<f64>>,
    /// The torque at each angle.
    pub torque: Vec<EngineTorque>,
    /// Mean of the total torque, N·m.
    pub mean_torque: f64,
    /// Indicated mean effective pressure, the gas torque's mean over `V_D / (4 pi)`, Pa.
    pub imep: f64,
    /// Friction mean effective pressure, Pa.
    pub fmep: f64,
    /// Half orders 0.5 .. 12 of the total torque as `amplitude sin(order theta + phase)`.
    pub orders: Vec<Order>,
}

/// One order of a periodic torque: `amplitude sin(order theta + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Order {
    /// Order (per revolution of the crank).
    pub order: f64,
    /// Amplitude, N·m.
    pub amplitude: f64,
    /// Phase, rad.
    pub phase: f64,
}

/// Highest order [`Engine::cycle`] resolves.
pub const HIGHEST_ORDER: f64 = 12.0;

impl Engine {
    /// The cycle at `point` and speed `speed` (rad/s), sampled every `resolution_deg` degrees
    /// (a divisor of 720 by which at least [`HIGHEST_ORDER`] is resolved; the caller checks).
    pub fn cycle(&self, point: &OperatingPoint, speed: f64, resolution_deg: f64) -> Cycle {
        let angle: Vec<f64> = cycle_angles_deg(resolution_deg).collect();
        let samples = angle.len();
        let torque: Vec<EngineTorque> = angle
            .iter()
            .map(|a| self.torque(point, a.to_radians(), speed))
            .collect();
        let cylinder_pressure = (0..self.spec.geometry.cylinders)
            .map(|c| {
                angle
                    .iter()
                    .map(|a| self.cylinder_pressure(point, c, a.to_radians()).0)
                    .collect()
            })
            .collect();
        let mean =
            |f: &dyn Fn(&EngineTorque) -> f64| torque.iter().map(f).sum::<f64>() / samples as f64;
        let per_pressure = self.spec.geometry.displacement() / (4.0 * PI);
        let totals: Vec<f64> = torque.iter().map(|t| t.total).collect();
        Cycle {
            mean_torque: mean(&|t| t.total),
            imep: mean(&|t| t.gas) / per_pressure,
            fmep: self.friction_mean_pressure(point, speed).0,
            orders: orders(&totals, HIGHEST_ORDER),
            crank_angle_deg: angle,
            cylinder_pressure,
            torque,
        }
    }

    /// [`Cycle::mean_torque`] alone: the mean of the total torque over the cycle's samples,
    /// without the pressures, parts and orders of [`Engine::cycle`].
    pub fn mean_torque(&self, point: &OperatingPoint, speed: f64, resolution_deg: f64) -> f64 {
        let (sum, samples) = cycle_angles_deg(resolution_deg).fold((0.0, 0), |(sum, n), a| {
            (sum + self.torque(point, a.to_radians(), speed).total, n + 1)
        });
        sum / samples as f64
    }
}

/// The crank angles (degrees) of one cycle's samples, from 0 every `resolution_deg`.
fn cycle_angles_deg(resolution_deg: f64) -> impl Iterator<Item = f64> {
    let samples = (720.0 / resolution_deg).round() as usize;
    (0..samples).map(move |k| k as f64 * resolution_deg)
}

/// The half orders 0.5 ..= `highest` of samples of one 720° cycle, uniform from crank angle 0
/// (the discrete Fourier coefficients, exact for a trigonometric polynomial below the samples'
/// Nyquist order). An order whose amplitude is rounding (below 1e-12 of the largest, such as the
/// odd orders of an inline four) has no phase: it is given as 0.
pub fn orders(samples: &[f64], highest: f64) -> Vec<Order> {
    let mut orders = fourier_orders(samples, highest);
    let largest = orders.iter().fold(0.0f64, |m, o| m.max(o.amplitude));
    for o in &mut orders {
        if o.amplitude < 1e-12 * largest {
            o.phase = 0.0;
        }
    }
    orders
}

fn fourier_orders(samples: &[f64], highest: f64) -> Vec<Order> {
    let n = samples.len();
    let harmonics = (2.0 * highest).round() as usize;
    (1..=harmonics.min(n / 2))
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, x) in samples.iter().enumerate() {
                let (s, c) = (2.0 * PI * (k * j % n) as f64 / n as f64).sin_cos();
                re += x * c;
                im -= x * s;
            }
            // x = A sin(alpha + phase) has the coefficient N A e^{i phase} / (2i).
            let (re, im) = (2.0 * re / n as f64, 2.0 * im / n as f64);
            Order {
                order: 0.5 * k as f64,
                amplitude: re.hypot(im),
                phase: (im.atan2(re) + 0.5 * PI).rem_euclid(2.0 * PI),
            }
        })
        .collect()
}
