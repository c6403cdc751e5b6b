//! The discrete line-contact model: the Hertzian scales, the grid, and the Reynolds residual
//! (central Poiseuille, upwind Couette, implicit-Euler squeeze) at a pressure field and `H0`,
//! with the per-node rheology of [`crate::lubrication::local_rheology`].

use super::{LineContact, LineProblem, LineSolverSettings, Squeeze, TimeScheme};
use crate::error::Result;
use crate::lubrication::couette::{CouetteRow, couette_row};
use crate::lubrication::deformation::LineDeformation;
use crate::lubrication::film_formulas::HertzLine;
use crate::lubrication::local_rheology::{Local, LocalRheology};

/// Hertzian scales of a contact.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    /// Hertz half-width `b`, m.
    pub(super) b: f64,
    /// Hertz pressure `p_H`, Pa.
    pub(super) p_h: f64,
    /// Reduced radius `R`, m.
    pub(super) r: f64,
    /// `lambda = 12 eta0 u_e R^2 / (b^3 p_H)`.
    pub(super) lambda: f64,
    pub(super) hertz: HertzLine,
}

impl Scales {
    pub(super) fn new(c: &LineContact) -> Result<Self> {
        let hertz = c.hertz()?;
        let b = hertz.half_width;
        let p_h = hertz.max_pressure;
        let lambda = 12.0 * c.lubricant.eta0 * c.entrainment_speed() * c.radius * c.radius
            / (b.powi(3) * p_h);
        Ok(Scales {
            b,
            p_h,
            r: c.radius,
            lambda,
            hertz,
        })
    }

    /// Film unit `b^2 / R`, m.
    pub(super) fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
}

/// Node positions `X = x / b` of the grid.
pub(super) fn grid(settings: &LineSolverSettings) -> Vec<f64> {
    let dx = settings.dx();
    (0..settings.nodes)
        .map(|i| settings.x_start + i as f64 * dx)
        .collect()
}

/// The model of one problem on one grid: rheology per node and the squeeze term.
pub(super) struct Model<'a> {
    pub(super) problem: &'a LineProblem,
    pub(super) settings: &'a LineSolverSettings,
    pub(super) s: Scales,
    /// The time-derivative term of a transient step.
    pub(super) squeeze: Option<SqueezeTerm>,
    /// Temperature, viscosity, density and Poiseuille coefficient per node.
    pub(super) rheology: LocalRheology<'a>,
}

impl<'a> Model<'a> {
    pub(super) fn new(
        problem: &'a LineProblem,
        settings: &'a LineSolverSettings,
        s: Scales,
    ) -> Self {
        let squeeze = problem.squeeze.as_ref().map(|q| {
            let dt_bar = q.dt * problem.contact.entrainment_speed() / s.b;
            let scale = problem.contact.lubricant.rho0 * s.h_scale();
            SqueezeTerm::new(q, settings, dt_bar, scale)
        });
        let c = &problem.contact;
        let rheology = LocalRheology::new(
            &c.lubricant,
            settings.rheology,
            c.temperature,
            &problem.temperature_rise,
            c.sliding_speed(),
            s.p_h,
            s.h_scale(),
            s.lambda,
        );
        Model {
            problem,
            settings,
            s,
            squeeze,
            rheology,
        }
    }
}

/// The time-derivative term of one node's residual, dimensionless: `k (a0_i rho_bar H_i -
/// known_i)`, with `k = dX/dT`; `known` holds the old time levels' part (the value at the node
/// for implicit Euler, the values at the characteristic feet for
/// [`TimeScheme::Characteristic`], whose Couette term is then part of this term).
pub(super) struct SqueezeTerm {
    pub(super) k: f64,
    pub(super) a0: Vec<f64>,
    pub(super) known: Vec<f64>,
    pub(super) characteristic: bool,
}

impl SqueezeTerm {
    /// The term of `q` on the grid of `settings`, with `dT = dt_bar` and the old levels
    /// divided by `scale` (kg/m^2 per unit of rho_bar H).
    fn new(q: &Squeeze, settings: &LineSolverSettings, dt_bar: f64, scale: f64) -> Self {
        let dx = settings.dx();
        let (a0, known) = q.transport_parts(settings.couette, dt_bar / dx);
        SqueezeTerm {
            k: dx / dt_bar,
            a0,
            known: known.iter().map(|v| v / scale).collect(),
            characteristic: q.scheme == TimeScheme::Characteristic,
        }
    }
}

impl Model<'_> {
    /// The Couette difference of node `i` of the film masses `rho_bar H` at i-2 .. i+1: none
    /// when the characteristic time scheme carries the Couette term, else the settings'
    /// scheme's.
    pub(super) fn couette_row(&self, i: usize, m: [f64; 4]) -> CouetteRow {
        match &self.squeeze {
            Some(q) if q.characteristic => CouetteRow::NONE,
            _ => couette_row(self.settings.couette, i, m),
        }
    }
}

/// The state of one Newton iterate: film, local properties and Reynolds residual.
pub(super) struct Evaluation {
    pub(super) h: Vec<f64>,
    pub(super) locals: Vec<Local>,
    /// Reynolds residual (scaled by dX) at interior nodes, 0 at the ends.
    pub(super) r: Vec<f64>,
}

/// Evaluates the film and the Reynolds residual at (P, H0); `kp` is scratch for `K P`.
pub(super) fn evaluate<D: LineDeformation>(
    m: &Model,
    def: &mut D,
    x: &[f64],
    p: &[f64],
    h0: f64,
    kp: &mut [f64],
) -> Evaluation {
    let n = p.len();
    let dx = m.settings.dx();
    def.apply(p, kp);
    let hs = m.s.h_scale();
    let h: Vec<f64> = (0..n)
        .map(|i| {
            h0 + 0.5 * x[i] * x[i] + kp[i] + m.problem.texture.get(i).copied().unwrap_or(0.0) / hs
        })
        .collect();
    let locals: Vec<Local> = (0..n).map(|i| m.rheology.local(i, p[i], h[i])).collect();
    let mut r = vec![0.0; n];
    for i in 1..n - 1 {
        let ep = 0.5 * (locals[i].eps + locals[i + 1].eps);
        let em = 0.5 * (locals[i].eps + locals[i - 1].eps);
        let mass = |k: usize| locals[k].rho * h[k];
        let upstream2 = if i >= 2 { mass(i - 2) } else { 0.0 };
        let mut couette = m
            .couette_row(i, [upstream2, mass(i - 1), mass(i), mass(i + 1)])
            .value;
        if let Some(q) = m.squeeze.as_ref() {
            couette += q.k * (q.a0[i] * locals[i].rho * h[i] - q.known[i]);
        }
        r[i] = (ep * (p[i + 1] - p[i]) - em * (p[i] - p[i - 1])) / dx - couette;
    }
    Evaluation { h, locals, r }
}
