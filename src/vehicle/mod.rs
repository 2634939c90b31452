//! The longitudinal vehicle that a driveline cut at its wheel hubs drives: per wheel a slip
//! tyre (Pacejka's Magic Formula, pure longitudinal slip) with first-order slip relaxation,
//! and the vehicle body with aerodynamic drag, rolling resistance, grade and longitudinal load
//! transfer.
//!
//! **Slip relaxation.** Each tyre's transient slip `kappa'` follows Pacejka's single contact
//! point model (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, section 7.2.2):
//! `sigma d(kappa')/dt + |V_x| kappa' = omega R - V_x` (the longitudinal deflection of the
//! contact patch is `u = sigma kappa'`), and the force is the Magic Formula at `kappa'`. It is
//! written in the slip velocity, not in `kappa = (omega R - V_x) / |V_x|`, so it stays
//! well-posed at and through standstill: there the patch is a spring of stiffness
//! `C_kappa / sigma` and the equation has no division by the speed. Below `low_speed` the slip
//! the formula takes is `kappa' + k_low (omega R - V_x)` with
//! `k_low = k (1 + cos(pi |V_x| / V_low)) / 2` (the low-speed damping of MF-Tyre's `k_Vlow0`,
//! Pacejka section 8.6, given per unit of slip stiffness): in the linear range a damper of
//! `k C_kappa` on the slip velocity, so that the patch spring does not ring at standstill, and
//! like the force itself bounded by the friction.
//!
//! **Loads.** `D = mu F_z` and `B = K_kappa / (C D)` with `K_kappa = c_kappa F_z`: `B` does not
//! depend on the load, so each force is its load times a function of its slip, and the load
//! transfer `(m a + drag + m g sin(grade)) h / L` (drag taken at the centre of gravity's
//! height; linear in the acceleration `a`) is solved exactly at every evaluation, not lagged.
//! Rolling resistance is each axle's coefficient times its load.
//!
//! **Integration.** Classical Runge-Kutta of order 4 in internal steps of at most
//! [`MAX_INTERNAL_STEP`], with the driven wheels' speeds given at the start and end of each
//! call (linear in between). The fastest motion it resolves is the undriven wheel on its
//! tyre's patch spring (`sqrt(R^2 C_kappa / (J sigma))`, some 23 Hz) and the slip relaxation
//! (`|V_x| / sigma`, 200 1/s at 40 m/s for 0.2 m): both far inside RK4's stability bound at
//! 1e-4 s.

use std::f64::consts::PI;

/// A vehicle file that cannot be read or does not describe a valid vehicle.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The file could not be read.
    #[error("{file}: cannot read: {cause}")]
    Io {
        /// The file.
        file: String,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// Not valid TOML, or a missing, unknown or mistyped field.
    #[error("{file}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// Parser message.
        message: String,
    },
    /// `format` is not `vehicle-model/1`.
    #[error("{file}: field 'format': expected \"vehicle-model/1\", found \"{found}\"")]
    Format {
        /// The file.
        file: String,
        /// What was found.
        found: String,
    },
    /// A value out of its range.
    #[error("{file}: field '{field}': {message}")]
    Field {
        /// The file.
        file: String,
        /// The field (`front.tyre.radius`).
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// The longest internal step of [`Vehicle::advance`], s.
pub const MAX_INTERNAL_STEP: f64 = 1e-4;

/// Speed below which rolling resistance fades to zero with `tanh(v / ROLLING_SMOOTHING)`, m/s.
pub const ROLLING_SMOOTHING: f64 = 0.05;

/// Pacejka's Magic Formula for the pure longitudinal force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagicFormula {
    /// Shape factor `C`, in (1, 2] (the curve rises to a peak and falls).
    pub shape: f64,
    /// Peak friction coefficient `mu` (`D = mu F_z`).
    pub friction: f64,
    /// Longitudinal slip stiffness per unit load `c_kappa` (`K_kappa = c_kappa F_z`), 1/unit slip.
    pub slip_stiffness: f64,
    /// Curvature factor `E`, below 1.
    pub curvature: f64,
}

impl MagicFormula {
    /// `B = c_kappa / (C mu)`.
    fn stiffness_factor(&self) -> f64 {
        self.slip_stiffness / (self.shape * self.friction)
    }

    /// Force per unit load at slip `kappa`: `mu sin(C atan(B k - E (B k - atan(B k))))`.
    pub fn normalized(&self, kappa: f64) -> f64 {
        let bk = self.stiffness_factor() * kappa;
        self.friction * (self.shape * (bk - self.curvature * (bk - bk.atan())).atan()).sin()
    }

    /// The longitudinal force at slip `kappa` and load `fz`, N.
    pub fn force(&self, kappa: f64, fz: f64) -> f64 {
        fz * self.normalized(kappa)
    }

    /// The slip on the rising branch (below the peak) at which the force per unit load is
    /// `ratio`; None above the peak.
    pub fn slip_of(&self, ratio: f64) -> Option<f64> {
        // The peak: C atan(...) = pi/2, i.e. B k - E (B k - atan(B k)) = tan(pi / (2 C)).
        let target = (PI / (2.0 * self.shape)).tan();
        let b = self.stiffness_factor();
        let inner = |k: f64| b * k - self.curvature * (b * k - (b * k).atan());
        let (mut low, mut high) = (0.0, 1.0 / b);
        while inner(high) < target {
            high *= 2.0;
            if high > 1e6 / b {
                return None; // no peak within any slip (E at 1 bounds the argument)
            }
        }
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if inner(mid) < target {
                low = mid
            } else {
                high = mid
            }
        }
        let peak = high;
        if ratio.abs() > self.normalized(peak) {
            return None;
        }
        let (mut low, mut high) = (0.0, peak);
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if self.normalized(mid) < ratio.abs() {
                low = mid
            } else {
                high = mid
            }
        }
        Some(0.5 * (low + high) * ratio.signum())
    }
}

/// One tyre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Its longitudinal force law.
    pub formula: MagicFormula,
    /// Rolling radius `R`, m.
    pub radius: f64,
    /// Relaxation length `sigma`, m.
    pub relaxation_length: f64,
    /// Rolling resistance coefficient (force per unit load).
    pub rolling_resistance: f64,
}

/// An axle of two equal wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// Whether the driveline turns it (its wheel speeds are inputs); an undriven axle's wheels
    /// roll on their own inertia.
    pub driven: bool,
    /// The tyre of both wheels.
    pub tyre: Tyre,
    /// Rotary inertia of one wheel with its tyre and brake, kg·m² (an undriven axle's; a
    /// driven axle's wheels are the driveline's, and this is 0).
    pub wheel_inertia: f64,
}

/// The vehicle: body, axles and air.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSpec {
    /// Mass, kg.
    pub mass: f64,
    /// Wheelbase `L`, m.
    pub wheelbase: f64,
    /// Distance of the centre of gravity behind the front axle, m.
    pub cg_to_front: f64,
    /// Height of the centre of gravity `h`, m.
    pub cg_height: f64,
    /// Drag area `C_d A`, m².
    pub drag_area: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Front axle.
    pub front: Axle,
    /// Rear axle.
    pub rear: Axle,
    /// Below this speed the low-speed damping fades in, m/s.
    pub low_speed: f64,
    /// Low-speed damping at standstill per unit of slip stiffness (s/m): the slip velocity's
    /// share of the slip the formula takes (in the linear range a damper of this times
    /// `C_kappa`, N·s/m).
    pub low_speed_damping: f64,
}

impl VehicleSpec {
    /// The axle of wheel `wheel` ([`WHEELS`]' order).
    pub fn axle(&self, wheel: usize) -> &Axle {
        if wheel < 2 { &self.front } else { &self.rear }
    }
}

/// The four wheels in the order front left, front right, rear left, rear right.
pub const WHEELS: usize = 4;

/// The state: body speed and position, each tyre's transient slip, each wheel's speed
/// (the driven ones as last given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Longitudinal velocity, m/s.
    pub velocity: f64,
    /// Position, m.
    pub position: f64,
    /// Transient slip `kappa'` of each tyre.
    pub slip: [f64; WHEELS],
    /// Wheel speeds, rad/s.
    pub wheel_speed: [f64; WHEELS],
}

/// What the body and tyres give at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    /// Each tyre's longitudinal force, N.
    pub fx: [f64; WHEELS],
    /// Each tyre's normal load, N.
    pub fz: [f64; WHEELS],
    /// Aerodynamic drag, N (opposing the motion).
    pub drag: f64,
    /// Rolling resistance, N (opposing the motion).
    pub rolling: f64,
    /// Grade force `m g sin(grade)`, N (pulling back uphill).
    pub grade: f64,
    /// Body acceleration, m/s².
    pub acceleration: f64,
}

/// A vehicle in motion.
#[derive(Debug, Clone)]
pub struct Vehicle {
    spec: VehicleSpec,
    state: VehicleState,
    time: f64,
}

impl Vehicle {
    /// A vehicle at `velocity` (m/s) with every wheel rolling without slip.
    pub fn new(spec: VehicleSpec, velocity: f64) -> Vehicle {
        let wheel_speed = std::array::from_fn(|w| velocity / spec.axle(w).tyre.radius);
        Vehicle {
            spec,
            state: VehicleState {
                velocity,
                position: 0.0,
                slip: [0.0; WHEELS],
                wheel_speed,
            },
            time: 0.0,
        }
    }

    /// The specification.
    pub fn spec(&self) -> &VehicleSpec {
        &self.spec
    }

    /// The current state.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// Time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Puts the vehicle in `state` at `time` (a saved state's).
    pub fn set_state(&mut self, state: VehicleState, time: f64) {
        self.state = state;
        self.time = time;
    }

    /// The current state with the driven wheels at `driven` (rad/s; undriven entries
    /// ignored): the state the forces are taken at between steps.
    pub fn state_at(&self, driven: [f64; WHEELS]) -> VehicleState {
        let mut at = self.state;
        for (w, (speed, &given)) in at.wheel_speed.iter_mut().zip(&driven).enumerate() {
            if self.axle(w).driven {
                *speed = given;
            }
        }
        at
    }

    fn axle(&self, wheel: usize) -> &Axle {
        self.spec.axle(wheel)
    }

    /// The forces at `state` on `grade` (rad).
    pub fn forces(&self, state: &VehicleState, grade: f64) -> Forces {
        let s = &self.spec;
        let v = state.velocity;
        let weight = s.mass * s.gravity;
        let (static_front, static_rear) = (
            weight * grade.cos() * (s.wheelbase - s.cg_to_front) / s.wheelbase,
            weight * grade.cos() * s.cg_to_front / s.wheelbase,
        );
        let grade_force = weight * grade.sin();
        // Each force is its load times its slip's function (B does not depend on the load).
        let unit: [f64; WHEELS] = std::array::from_fn(|w| {
            let slip = state.slip[w] + self.low_speed_slip(w, state);
            self.axle(w).tyre.formula.normalized(slip)
        });
        let drag = 0.5 * s.air_density * s.drag_area * v * v.abs();
        let rolling_sign = (v / ROLLING_SMOOTHING).tanh();
        // Per axle, force per unit of its load: the tyres' less their rolling resistance.
        let (front, rear) = (
            0.5 * (unit[0] + unit[1]) - rolling_sign * s.front.tyre.rolling_resistance,
            0.5 * (unit[2] + unit[3]) - rolling_sign * s.rear.tyre.rolling_resistance,
        );
        // The ground forces' pitch moment about the centre of gravity moves
        // X h / L = (m a + drag + grade force) h / L from the front axle to the rear (drag
        // taken at the centre of gravity's height). With m a = F_f front + F_r rear
        // - drag - grade and F_f = F_f0 - X h / L, F_r = F_r0 + X h / L, X is linear in a:
        let t = s.cg_height / s.wheelbase;
        let driving = static_front * front + static_rear * rear;
        let lever = 1.0 - t * (rear - front);
        let acceleration = driving / (s.mass * lever) - (drag + grade_force) / s.mass;
        let moved = t * (s.mass * acceleration + drag + grade_force);
        let (front_load, rear_load) = (static_front - moved, static_rear + moved);
        let rolling = rolling_sign
            * (s.front.tyre.rolling_resistance * front_load
                + s.rear.tyre.rolling_resistance * rear_load);
        let fz = [
            0.5 * front_load,
            0.5 * front_load,
            0.5 * rear_load,
            0.5 * rear_load,
        ];
        let fx = std::array::from_fn(|w| fz[w] * unit[w]);
        Forces {
            fx,
            fz,
            drag,
            rolling,
            grade: grade_force,
            acceleration,
        }
    }

    /// The low-speed damping's share of wheel `w`'s slip.
    fn low_speed_slip(&self, w: usize, state: &VehicleState) -> f64 {
        let s = &self.spec;
        let speed = state.velocity.abs();
        if speed >= s.low_speed {
            return 0.0;
        }
        let fade = 0.5 * (1.0 + (PI * speed / s.low_speed).cos());
        let radius = self.axle(w).tyre.radius;
        s.low_speed_damping * fade * (state.wheel_speed[w] * radius - state.velocity)
    }

    /// The time derivative of `state` with the driven wheels at `driven` (rad/s).
    fn derivative(&self, state: &VehicleState, driven: [f64; WHEELS], grade: f64) -> VehicleState {
        let mut at = *state;
        for (w, (speed, &given)) in at.wheel_speed.iter_mut().zip(&driven).enumerate() {
            if self.axle(w).driven {
                *speed = given;
            }
        }
        let f = self.forces(&at, grade);
        let v = at.velocity;
        VehicleState {
            velocity: f.acceleration,
            position: v,
            slip: std::array::from_fn(|w| {
                let tyre = &self.axle(w).tyre;
                (at.wheel_speed[w] * tyre.radius - v - v.abs() * at.slip[w])
                    / tyre.relaxation_length
            }),
            wheel_speed: std::array::from_fn(|w| {
                let axle = self.axle(w);
                if axle.driven {
                    0.0
                } else {
                    -f.fx[w] * axle.tyre.radius / axle.wheel_inertia
                }
            }),
        }
    }

    /// Advances over `h` (s) with the driven wheels' speeds going linearly from `from` to `to`
    /// (rad/s; entries of undriven wheels are ignored) on `grade` (rad).
    pub fn advance(&mut self, h: f64, from: [f64; WHEELS], to: [f64; WHEELS], grade: f64) {
        let n = (h / MAX_INTERNAL_STEP).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        let at = |k: f64| -> [f64; WHEELS] {
            std::array::from_fn(|w| from[w] + (to[w] - from[w]) * k / n as f64)
        };
        for i in 0..n {
            let y = self.state;
            let (u0, um, u1) = (at(i as f64), at(i as f64 + 0.5), at(i as f64 + 1.0));
            let k1 = self.derivative(&y, u0, grade);
            let k2 = self.derivative(&axpy(&y, 0.5 * dt, &k1), um, grade);
            let k3 = self.derivative(&axpy(&y, 0.5 * dt, &k2), um, grade);
            let k4 = self.derivative(&axpy(&y, dt, &k3), u1, grade);
            let mut next = combine(&y, dt / 6.0, [&k1, &k2, &k2, &k3, &k3, &k4]);
            for (w, (speed, &given)) in next.wheel_speed.iter_mut().zip(&u1).enumerate() {
                if self.axle(w).driven {
                    *speed = given;
                }
            }
            self.state = next;
        }
        self.time += h;
    }
}

/// `y + h k`, entry by entry.
fn axpy(y: &VehicleState, h: f64, k: &VehicleState) -> VehicleState {
    combine(y, h, [k])
}

/// `y + h (k_1 + k_2 + ...)`, entry by entry.
fn combine<const N: usize>(y: &VehicleState, h: f64, ks: [&VehicleState; N]) -> VehicleState {
    let sum = |f: &dyn Fn(&VehicleState) -> f64| ks.iter().map(|k| f(k)).sum::<f64>();
    VehicleState {
        velocity: y.velocity + h * sum(&|k| k.velocity),
        position: y.position + h * sum(&|k| k.position),
        slip: std::array::from_fn(|w| y.slip[w] + h * sum(&|k| k.slip[w])),
        wheel_speed: std::array::from_fn(|w| y.wheel_speed[w] + h * sum(&|k| k.wheel_speed[w])),
    }
}
