//! What the coupled loop asks of a contact model at one mesh position, and what it gets back.

use serde::Serialize;

use crate::error::Result;
use crate::gear::FrictionTable;
use crate::lubrication::SolveStatus;

/// The load and kinematics of one tooth pair at one position of its path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PositionInput {
    /// LOA position, m from the pitch point (negative towards A).
    pub s: f64,
    /// Dynamic normal force of the tooth pair, N (0 when the teeth are apart).
    pub force: f64,
    /// Face width, m.
    pub face_width: f64,
    /// Reduced radius of curvature `rho1 rho2 / (rho1 + rho2)`, m.
    pub radius: f64,
    /// Pinion surface speed along the path normal, m/s.
    pub u1: f64,
    /// Gear surface speed, m/s.
    pub u2: f64,
}

impl PositionInput {
    /// Sliding speed `u1 - u2`, m/s.
    pub fn sliding_speed(&self) -> f64 {
        self.u1 - self.u2
    }
}

/// The spread of a moving-texture window at one position, whose means are the position's
/// headline outputs ([`crate::lubrication::transient::WindowResult`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindowFigures {
    /// Time steps of the window (warm-up not counted).
    pub steps: usize,
    /// Largest relative change of the window means of the central film, the friction and
    /// `C_m` at the window's last doubling (NaN without doubling): above the doubling
    /// tolerance the averages are not stationary.
    pub mean_change: f64,
    /// Beat periods of the two textured flanks in the window (`duration |u1 - u2| / L`; NaN
    /// unless both flanks carry a texture with a profile period): below 1 the window has not
    /// seen every relative phase of the two textures.
    pub beats: f64,
    /// Smallest friction coefficient over the window (signed with `u_s`).
    pub mu_min: f64,
    /// Largest friction coefficient over the window.
    pub mu_max: f64,
    /// Standard deviation of the friction coefficient over the window.
    pub mu_std: f64,
    /// Standard deviation of `C_m` over the window, N s/m (for the whole tooth pair).
    pub c_m_std: f64,
    /// Time step of the window, s (one cell of the position's grid at the entrainment
    /// speed, `dx / u_e`, model §7).
    pub dt: f64,
}

/// The contact model's answer at one position. Forces are for the whole tooth pair (per-width
/// results times the face width) and signed with the sliding speed `u_s = u1 - u2` as the
/// lubrication solver reports them; the loop turns them into x-forces on the pinion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionOutput {
    /// LOA position, m.
    pub s: f64,
    /// Normal force of the pair, N.
    pub force: f64,
    /// Sliding speed `u1 - u2`, m/s.
    pub sliding_speed: f64,
    /// True when the contact solve converged (false also when it failed outright).
    pub converged: bool,
    /// Friction force (film shear plus boundary friction), N, signed with `u_s`.
    pub friction: f64,
    /// Friction coefficient `friction / force` (signed with `u_s`).
    pub mu: f64,
    /// Viscous damping `C_m` of Eq. 25, N s/m.
    pub c_m: f64,
    /// Sliding friction `F_s` of Eq. 25, N, signed with `u_s`.
    pub f_s: f64,
    /// Rolling friction `F_r` of Eq. 25, N.
    pub f_r: f64,
    /// Central film thickness, m.
    pub h_central: f64,
    /// Minimum film thickness, m.
    pub h_min: f64,
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Fraction of the load carried by asperity contact.
    pub contact_load_ratio: f64,
    /// Maximum surface flash-temperature rise, K (0 when isothermal).
    pub flash_temperature_max: f64,
    /// Maximum contact temperature, K (bulk temperature when isothermal).
    pub max_contact_temperature: f64,
    /// Newton iterations of the last EHL solve.
    pub iterations: usize,
    /// Thermal coupling iterations (0 when isothermal).
    pub thermal_iterations: usize,
    /// Wall-clock time of this solve, s.
    pub seconds: f64,
    /// Grid spacing along x of the solve, m (the domain in Hertz half-widths over the nodes,
    /// times the half-width of the position's grid; NaN when unloaded).
    pub grid_spacing: f64,
    /// Why the solve is not to be trusted, if it is not (empty otherwise).
    pub note: String,
    /// The window's spread when the position is a moving-texture window (None otherwise).
    pub window: Option<WindowFigures>,
}

impl PositionOutput {
    /// The output of an unloaded position (teeth apart): no friction, no damping.
    pub fn unloaded(input: &PositionInput, bulk_temperature: f64) -> Self {
        PositionOutput {
            s: input.s,
            force: input.force,
            sliding_speed: input.sliding_speed(),
            converged: true,
            friction: 0.0,
            mu: 0.0,
            c_m: 0.0,
            f_s: 0.0,
            f_r: 0.0,
            h_central: f64::NAN,
            h_min: f64::NAN,
            p_max: 0.0,
            contact_load_ratio: 0.0,
            flash_temperature_max: 0.0,
            max_contact_temperature: bulk_temperature,
            iterations: 0,
            thermal_iterations: 0,
            seconds: 0.0,
            grid_spacing: f64::NAN,
            note: "unloaded".into(),
            window: None,
        }
    }
}

/// The figures of one TEHL solve per unit face width (line model, strip model), from which
/// `PositionOutput::of_solve` builds the loop's output.
#[derive(Debug, Clone, Copy)]
pub struct SolveFigures {
    /// Friction force per width, N/m.
    pub friction: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// C_m per width, N s/m^2.
    pub c_m: f64,
    /// F_s per width, N/m.
    pub f_s: f64,
    /// F_r per width, N/m.
    pub f_r: f64,
    /// Central film, m.
    pub h_central: f64,
    /// Minimum film, m.
    pub h_min: f64,
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Asperity load ratio.
    pub contact_load_ratio: f64,
    /// Newton iterations of the last EHL solve.
    pub iterations: usize,
    /// How the last EHL solve ended (the thermal coupling may still have failed).
    pub status: SolveStatus,
    /// Its final residual.
    pub residual: f64,
}

impl PositionOutput {
    /// The output of a TEHL model's solve at `input`: per-width figures times the face
    /// width, the flash temperature above `bulk_temperature`, and a note when the solve
    /// (EHL, or the thermal coupling unless `isothermal`) did not converge or the minimum
    /// film is negative.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn of_solve(
        input: &PositionInput,
        f: &SolveFigures,
        converged: bool,
        isothermal: bool,
        flash: f64,
        bulk_temperature: f64,
        thermal_iterations: usize,
        seconds: f64,
    ) -> Self {
        let note = if !converged {
            format!(
                "EHL {:?} after {} iterations (residual {:.2e}){}",
                f.status,
                f.iterations,
                f.residual,
                if f.status == SolveStatus::Converged && !isothermal {
                    "; the thermal coupling did not converge"
                } else {
                    ""
                }
            )
        } else if f.h_min < -crate::lubrication::line::FILM_ROUND_OFF {
            format!(
                "negative minimum film {:.3e} m: mixed regime not resolved at this grid",
                f.h_min
            )
        } else {
            String::new()
        };
        let w = input.face_width;
        PositionOutput {
            s: input.s,
            force: input.force,
            sliding_speed: input.sliding_speed(),
            converged,
            friction: f.friction * w,
            mu: f.mu,
            c_m: f.c_m * w,
            f_s: f.f_s * w,
            f_r: f.f_r * w,
            h_central: f.h_central,
            h_min: f.h_min,
            p_max: f.p_max,
            contact_load_ratio: f.contact_load_ratio,
            flash_temperature_max: flash,
            max_contact_temperature: bulk_temperature + flash,
            iterations: f.iterations,
            thermal_iterations,
            seconds,
            grid_spacing: f64::NAN,
            note,
            window: None,
        }
    }
}

/// A start for a position's first solve carried over from the same problem solved by another
/// model (the same model on a coarser grid): the film temperature rise that solve converged
/// with, as a profile over the rolling coordinate, and for the line model its converged
/// steady solution. It only moves where the solve starts, not its fixed point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PositionSeed {
    /// Node coordinates along the rolling direction, m, increasing (0 at the contact centre).
    pub x: Vec<f64>,
    /// Film temperature rise above the bulk temperature at `x`, K.
    pub temperature_rise: Vec<f64>,
    /// Line model: the converged steady solution on the nodes `x` (a moving position's
    /// steady start), whose pressure and film constant start the new grid's solve
    /// ([`PositionSeed::line_start_on`]); `None`: none.
    pub line: Option<crate::lubrication::line::LineSolution>,
}

impl PositionSeed {
    /// The rise at the coordinates `x` (m): linear between the seed's nodes, its end values
    /// beyond its ends (zero everywhere for an empty seed).
    pub fn rise_at(&self, x: &[f64]) -> Vec<f64> {
        resample_linear(&self.x, &self.temperature_rise, x)
    }

    /// A warm start of a line solve on the nodes `x` (m) from [`PositionSeed::line`]: its
    /// pressure resampled linearly onto `x`, its film constant `h0` (the only fields a warm
    /// start reads; the others stay the seed's). `None` without a line solution.
    pub fn line_start_on(&self, x: &[f64]) -> Option<crate::lubrication::line::LineSolution> {
        let line = self.line.as_ref()?;
        Some(crate::lubrication::line::LineSolution {
            pressure: resample_linear(&line.x, &line.pressure, x),
            x: x.to_vec(),
            ..line.clone()
        })
    }
}

/// `values` given at the increasing nodes `xs`, at `x`: linear between nodes, the end values
/// beyond the ends (zeros when there are no nodes).
fn resample_linear(xs: &[f64], values: &[f64], x: &[f64]) -> Vec<f64> {
    let m = xs.len().min(values.len());
    if m == 0 {
        return vec![0.0; x.len()];
    }
    x.iter()
        .map(|&xi| {
            if xi <= xs[0] {
                return values[0];
            }
            if xi >= xs[m - 1] {
                return values[m - 1];
            }
            let j = xs[..m].partition_point(|&v| v <= xi).clamp(1, m - 1);
            let t = (xi - xs[j - 1]) / (xs[j] - xs[j - 1]);
            values[j - 1] + t * (values[j] - values[j - 1])
        })
        .collect()
}

/// A contact model of the coupled loop: solves one position, optionally warm-started from its
/// own state of the previous iteration at the same position. Implementations must be
/// deterministic (the same input and warm state give the same output) so that the loop gives
/// identical results on any number of threads.
pub trait ContactModel: Sync {
    /// What the model keeps between iterations at one position (e.g. the converged fields).
    type State: Send + Sync + Clone;

    /// Solves the contact at `input`.
    fn solve(
        &self,
        input: &PositionInput,
        warm: Option<&Self::State>,
    ) -> Result<(PositionOutput, Option<Self::State>)>;

    /// Bulk (inlet) temperature, K, reported for unloaded positions.
    fn bulk_temperature(&self) -> f64;

    /// The seed a model of the same problem on another grid can start from
    /// ([`ContactModel::solve_seeded`]), taken from a converged state of this one; `None`
    /// (the default): the model has nothing to carry over.
    fn seed(&self, _state: &Self::State) -> Option<PositionSeed> {
        None
    }

    /// Solves the contact at `input` without a warm state of its own, starting from `seed`
    /// (a converged state of another model of the same problem). The default ignores the
    /// seed: [`ContactModel::solve`] without a warm state.
    fn solve_seeded(
        &self,
        input: &PositionInput,
        _seed: &PositionSeed,
    ) -> Result<(PositionOutput, Option<Self::State>)> {
        self.solve(input, None)
    }
}

/// A contact model that returns a fixed friction table (interpolated at each position), in the
/// lubrication solver's sign convention: `C_m`, and `F_s`, `F_r` signed with `u_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedFriction {
    /// The table: `s` (m), `c_m` (N s/m), `f_s`, `f_r` (N, signed with `u_s`).
    pub table: FrictionTable,
}

impl ContactModel for FixedFriction {
    type State = ();

    fn solve(
        &self,
        input: &PositionInput,
        _warm: Option<&()>,
    ) -> Result<(PositionOutput, Option<()>)> {
        let (c_m, f_s, f_r) = self.table.eval(input.s);
        let mut out = PositionOutput::unloaded(input, self.bulk_temperature());
        out.c_m = c_m;
        out.f_s = f_s;
        out.f_r = f_r;
        out.friction = f_s;
        out.mu = if input.force > 0.0 {
            f_s / input.force
        } else {
            0.0
        };
        out.note = String::new();
        Ok((out, None))
    }

    fn bulk_temperature(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's rise is linear between its nodes (exact at them and for a linear profile
    /// anywhere inside), takes its end values beyond its ends, and is zero when empty.
    #[test]
    fn seed_rise_is_linear_between_nodes_and_held_beyond_the_ends() {
        let x: Vec<f64> = (0..5).map(|i| -2e-4 + 1e-4 * i as f64).collect();
        let seed = PositionSeed {
            temperature_rise: x.iter().map(|v| 10.0 + 3e4 * v).collect(),
            x: x.clone(),
            line: None,
        };
        assert_eq!(seed.rise_at(&x), seed.temperature_rise);
        assert!(seed.line_start_on(&x).is_none());
        let inside = [-1.75e-4, -3e-5, 0.0, 1.2e-4, 1.999e-4];
        for (r, xi) in seed.rise_at(&inside).iter().zip(inside) {
            assert!((r - (10.0 + 3e4 * xi)).abs() < 1e-12, "{xi}: {r}");
        }
        assert_eq!(seed.rise_at(&[-1.0, 1.0]), vec![4.0, 16.0]);
        assert_eq!(PositionSeed::default().rise_at(&[0.0, 1.0]), vec![0.0; 2]);
    }
}
