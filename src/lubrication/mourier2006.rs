//! The published real-world check of the transient point-contact solver: a single micro-dimple
//! on a ball passing through a circular EHL contact (Mourier, Mazuyer, Lubrecht & Donnet,
//! Tribol. Int. 39 (2006) 1745–1756), with the measured and simulated centre-line films
//! digitised by Hansen et al. (Tribol. Lett. 70 (2022) 80; public domain) in
//! `data/mourier-2006/` (`case.json` and 30 CSV files, µm / nm / MPa).
//!
//! [`load_case`] reads the four groups (SRR 0 and -0.5; deep dimple vs measured film, shallow
//! dimple vs Mourier's simulation) from `case.json`; [`run_group`] marches the
//! [`AreaSolver`] with the dimple moving at the ball speed from `x_c = -3a` past the last
//! snapshot and keeps the centre-line film and pressure of every step; [`compare_film`] and
//! [`compare_pressure`] apply the comparison protocol of the case (linear interpolation onto
//! the digitised x; film RMS and bias over `|x| <= 140 µm`, `h <= 330 nm`; clipped points
//! only checked to exceed 330 nm; pressure RMS over all points).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::area::{
    AreaContact, AreaGeometry, AreaSolution, AreaSolver, AreaSolverSettings, Cavitation,
};
use super::area_transient::{AreaWindow, solve_area_window};
use super::line::{CouetteScheme, Rheology};
use super::rheology::Lubricant;
use crate::error::{CimtError, Result};

/// Ball radius, m.
pub const BALL_RADIUS: f64 = 12.5e-3;
/// Normal load, N.
pub const LOAD: f64 = 15.0;
/// Reduced modulus E', Pa.
pub const E_REDUCED: f64 = 110e9;
/// Film mask of the protocol: |x| <= 140 µm.
pub const MASK_X: f64 = 140e-6;
/// Film mask of the protocol: digitised films above 330 nm are clipped.
pub const MASK_H: f64 = 330e-9;

/// The case's lubricant: eta0 = 0.25 Pa s, Roelands with alpha = 22 GPa^-1 (z = 0.52054,
/// p0 = 1.96e8 Pa), Dowson–Higginson density; isothermal.
pub fn lubricant() -> Lubricant {
    Lubricant {
        eta0: 0.25,
        roelands_z: 0.52054,
        roelands_p0: 1.96e8,
        rho0: 850.0,
        dh_a: 5.9e8,
        dh_b: 1.34,
        ..Lubricant::default()
    }
}

/// The contact at mean speed `u_mean` (m/s) and slide-to-roll ratio
/// `srr = (u_ball - u_disc)/(u_ball + u_disc)`; body 1 is the ball.
pub fn contact(u_mean: f64, srr: f64) -> AreaContact {
    let lubricant = lubricant();
    AreaContact {
        load: LOAD,
        geometry: AreaGeometry::Point {
            radius_x: BALL_RADIUS,
            radius_y: BALL_RADIUS,
        },
        e_reduced: E_REDUCED,
        u1: u_mean * (1.0 + srr),
        u2: u_mean * (1.0 - srr),
        lubricant,
        temperature: lubricant.t0,
    }
}

/// The dimple depth profile `h_d(r) = d cos(pi s/2) exp(-2 s^2)`, `s = r/(1.2 R)`, m
/// (positive: a recess, deepens the gap). `cut`: zero beyond `s = 1` (a pure recess); without
/// it the expression leaves a raised rim of up to 0.01735 d at r = 1.44 R (the reproduction's
/// form).
pub fn dimple(r: f64, radius: f64, depth: f64, cut: bool) -> f64 {
    crate::texture::parametric::mourier_dimple_depth(r, radius, depth, cut)
}

/// One snapshot of a group: the dimple position to compare at and the digitised files.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Snapshot number (1..5).
    pub number: usize,
    /// Dimple centre at which to compare (the case's recommended position), m.
    pub dimple_x: f64,
    /// Film profile file (absolute path).
    pub film_file: PathBuf,
    /// Pressure profile file, for the simulated groups.
    pub pressure_file: Option<PathBuf>,
}

/// One group of the case.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Identifier, e.g. `ssr0_exp`.
    pub id: String,
    /// True for the measured-film groups (deep dimple).
    pub measured: bool,
    /// Slide-to-roll ratio.
    pub srr: f64,
    /// Mean speed, m/s.
    pub u_mean: f64,
    /// Ball (dimple) speed, m/s.
    pub u_ball: f64,
    /// Dimple radius parameter R, m.
    pub radius: f64,
    /// Dimple depth d, m.
    pub depth: f64,
    /// The five snapshots.
    pub snapshots: Vec<Snapshot>,
}

#[derive(Deserialize)]
struct CaseFile {
    groups: Vec<GroupFile>,
}

#[derive(Deserialize)]
struct GroupFile {
    id: String,
    slide_to_roll_ratio: f64,
    u_mean_m_s: f64,
    u_ball_m_s: f64,
    #[serde(rename = "dimple_radius_R_m")]
    dimple_radius: f64,
    dimple_depth_d_m: f64,
    snapshots: Vec<SnapshotFile>,
}

#[derive(Deserialize)]
struct SnapshotFile {
    snapshot: usize,
    recommended_x1_c_um: f64,
    gap_height: FileRef,
    pressure: Option<FileRef>,
}

#[derive(Deserialize)]
struct FileRef {
    file: String,
}

/// Reads `case.json` of the directory `dir` (which also holds the CSV files).
pub fn load_case(dir: &Path) -> Result<Vec<Group>> {
    let path = dir.join("case.json");
    let text = std::fs::read_to_string(&path).map_err(|e| CimtError::io(&path, e))?;
    let case: CaseFile = serde_json::from_str(&text).map_err(|e| CimtError::Parse {
        what: path.display().to_string(),
        message: e.to_string(),
    })?;
    // File names in case.json are relative to the reference folder ("data/...").
    let local = |f: &str| dir.join(Path::new(f).file_name().unwrap_or_default());
    Ok(case
        .groups
        .into_iter()
        .map(|g| Group {
            measured: g.id.ends_with("_exp"),
            id: g.id,
            srr: g.slide_to_roll_ratio,
            u_mean: g.u_mean_m_s,
            u_ball: g.u_ball_m_s,
            radius: g.dimple_radius,
            depth: g.dimple_depth_d_m,
            snapshots: g
                .snapshots
                .into_iter()
                .map(|s| Snapshot {
                    number: s.snapshot,
                    dimple_x: s.recommended_x1_c_um * 1e-6,
                    film_file: local(&s.gap_height.file),
                    pressure_file: s.pressure.map(|p| local(&p.file)),
                })
                .collect(),
        })
        .collect())
}

/// Reads one digitised profile: `(x in m, value in SI)` with `scale` converting the second
/// column (1e-9 for nm, 1e6 for MPa).
pub fn read_profile(path: &Path, scale: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut rdr = csv::Reader::from_path(path).map_err(|e| CimtError::Format {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let (mut x, mut v) = (Vec::new(), Vec::new());
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| CimtError::Format {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let num = |k: usize| -> Result<f64> {
            rec.get(k)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| CimtError::Format {
                    path: path.display().to_string(),
                    message: format!("line {}: column {} is not a number", line + 2, k + 1),
                })
        };
        x.push(num(0)? * 1e-6);
        v.push(num(1)? * scale);
    }
    Ok((x, v))
}

/// The centre-line history of a run: film and pressure along y = 0 at every step.
#[derive(Debug, Clone, PartialEq)]
pub struct CentreLine {
    /// Node x positions, m.
    pub x: Vec<f64>,
    /// Dimple centre at each recorded step (the steady start first), m.
    pub dimple_x: Vec<f64>,
    /// Film along y = 0 per step, m.
    pub film: Vec<Vec<f64>>,
    /// Pressure along y = 0 per step, Pa.
    pub pressure: Vec<Vec<f64>>,
    /// Newton iterations per step.
    pub iterations: Vec<usize>,
    /// True when every step converged.
    pub converged: bool,
    /// Largest per-step relative mass-balance error.
    pub mass_balance_error: f64,
    /// Wall time of the run, s.
    pub seconds: f64,
}

impl CentreLine {
    /// Film and pressure at dimple position `x_c` (m), linear in time between the two
    /// recorded steps around it; `None` outside the recorded range.
    pub fn at(&self, x_c: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let k = self
            .dimple_x
            .windows(2)
            .position(|w| w[0] <= x_c && x_c <= w[1])?;
        let t = (x_c - self.dimple_x[k]) / (self.dimple_x[k + 1] - self.dimple_x[k]);
        let mix = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter()
                .zip(b)
                .map(|(u, v)| u * (1.0 - t) + v * t)
                .collect()
        };
        Some((
            mix(&self.film[k], &self.film[k + 1]),
            mix(&self.pressure[k], &self.pressure[k + 1]),
        ))
    }
}

/// Settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Nodes per direction over `|x|, |y| <= 3a` (default 129; the reproduction used 257).
    pub nodes: usize,
    /// Cut the dimple off at r = 1.2 R (no rim).
    pub cut: bool,
    /// Couette scheme (default second order).
    pub couette: CouetteScheme,
    /// Cavitation model (default the Reynolds condition; the reproduction used JFO).
    pub cavitation: Cavitation,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            nodes: 129,
            cut: false,
            couette: CouetteScheme::SecondOrder,
            cavitation: Cavitation::Reynolds,
        }
    }
}

/// Marches one group: the dimple starts at `x_c = -3a` (steady solution there) and moves at
/// the ball speed, `dt = dx / u_mean`, until it is past `last_x` (m) by two steps.
/// `progress(step, steps)` is called after every step.
pub fn run_group(
    group: &Group,
    settings: &RunSettings,
    last_x: f64,
    mut progress: impl FnMut(usize, usize),
) -> Result<CentreLine> {
    let started = std::time::Instant::now();
    let c = contact(group.u_mean, group.srr);
    let n = settings.nodes;
    let s = AreaSolverSettings {
        nx: n,
        ny: n,
        x_start: -3.0,
        x_end: 3.0,
        y_half: 3.0,
        rheology: Rheology::Newtonian,
        couette: settings.couette,
        cavitation: settings.cavitation,
        ..Default::default()
    };
    let mut solver = AreaSolver::new(&c, &s)?;
    let a = c.hertz_scales()?.0;
    let x0 = -3.0 * a;
    let dx = 6.0 * a / (n - 1) as f64;
    let dt = dx / group.u_mean;
    let steps = (((last_x - x0) / (group.u_ball * dt)).ceil() as usize + 2).max(1);
    let (radius, depth, cut, u_ball) = (group.radius, group.depth, settings.cut, group.u_ball);
    let gap = move |x: &[f64], y: &[f64], t: f64| -> Vec<f64> {
        let xc = x0 + u_ball * t;
        let mut out = Vec::with_capacity(x.len() * y.len());
        for &yj in y {
            for &xi in x {
                out.push(dimple(
                    ((xi - xc).powi(2) + yj * yj).sqrt(),
                    radius,
                    depth,
                    cut,
                ));
            }
        }
        out
    };
    let centre = |sol: &AreaSolution| {
        let j = sol.row_near(0.0);
        sol.row(j)
    };
    let mut hist = CentreLine {
        x: solver.x(),
        dimple_x: Vec::new(),
        film: Vec::new(),
        pressure: Vec::new(),
        iterations: Vec::new(),
        converged: true,
        mass_balance_error: 0.0,
        seconds: 0.0,
    };
    let window = AreaWindow {
        dt,
        steps,
        warmup_steps: 0,
    };
    let mut records: Vec<(f64, Vec<f64>, Vec<f64>, usize)> = Vec::with_capacity(steps + 1);
    let r = solve_area_window(&mut solver, &c, &gap, &window, |k, t, sol| {
        let (p, h) = centre(sol);
        records.push((x0 + u_ball * t, h, p, sol.iterations));
        progress(k, steps);
    })?;
    let (p0, h0) = centre(&r.initial);
    hist.dimple_x.push(x0);
    hist.film.push(h0);
    hist.pressure.push(p0);
    hist.iterations.push(r.initial.iterations);
    for (xc, h, p, it) in records {
        hist.dimple_x.push(xc);
        hist.film.push(h);
        hist.pressure.push(p);
        hist.iterations.push(it);
    }
    hist.converged = r.converged_all;
    hist.mass_balance_error = r.mass_balance_error;
    hist.seconds = started.elapsed().as_secs_f64();
    Ok(hist)
}

/// Film comparison of one snapshot.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FilmComparison {
    /// RMS difference over the masked points, m.
    pub rms: f64,
    /// Mean difference (solver - data) over the masked points, m.
    pub bias: f64,
    /// Masked points used.
    pub points: usize,
    /// Clipped points (|x| <= 140 µm, h_data > 330 nm).
    pub clipped: usize,
    /// Clipped points where the solver film is not above 330 nm.
    pub clipped_failed: usize,
    /// The x shift of the solver profile (m, in 0.5 µm steps over ±20 µm) that minimizes the
    /// masked RMS: the dimple position error.
    pub best_shift: f64,
    /// The RMS at that shift, m.
    pub rms_at_best_shift: f64,
}

/// Linear interpolation of `(x, v)` (x ascending) at `xq`; clamped at the ends.
pub fn interpolate(x: &[f64], v: &[f64], xq: f64) -> f64 {
    let n = x.len();
    if n == 0 {
        return f64::NAN;
    }
    if xq <= x[0] {
        return v[0];
    }
    if xq >= x[n - 1] {
        return v[n - 1];
    }
    let k = x.partition_point(|&a| a <= xq).saturating_sub(1).min(n - 2);
    let t = (xq - x[k]) / (x[k + 1] - x[k]);
    v[k] * (1.0 - t) + v[k + 1] * t
}

fn film_metrics(sx: &[f64], sh: &[f64], dx: &[f64], dh: &[f64], shift: f64) -> (f64, f64, usize) {
    let (mut s2, mut s1, mut n) = (0.0, 0.0, 0);
    for (&x, &h) in dx.iter().zip(dh) {
        if x.abs() <= MASK_X && h <= MASK_H {
            let d = interpolate(sx, sh, x - shift) - h;
            s2 += d * d;
            s1 += d;
            n += 1;
        }
    }
    if n == 0 {
        return (f64::NAN, f64::NAN, 0);
    }
    ((s2 / n as f64).sqrt(), s1 / n as f64, n)
}

/// Compares a solver centre-line film `(sx, sh)` with a digitised one `(dx, dh)` (all SI).
pub fn compare_film(sx: &[f64], sh: &[f64], dx: &[f64], dh: &[f64]) -> FilmComparison {
    let (rms, bias, points) = film_metrics(sx, sh, dx, dh, 0.0);
    let (mut clipped, mut clipped_failed) = (0, 0);
    for (&x, &h) in dx.iter().zip(dh) {
        if x.abs() <= MASK_X && h > MASK_H {
            clipped += 1;
            if interpolate(sx, sh, x) <= MASK_H {
                clipped_failed += 1;
            }
        }
    }
    let (mut best_shift, mut best) = (0.0, rms);
    for k in -40..=40 {
        let shift = k as f64 * 0.5e-6;
        let (r, _, _) = film_metrics(sx, sh, dx, dh, shift);
        if r < best {
            best = r;
            best_shift = shift;
        }
    }
    FilmComparison {
        rms,
        bias,
        points,
        clipped,
        clipped_failed,
        best_shift,
        rms_at_best_shift: best,
    }
}

/// RMS pressure difference over all digitised points (negative digitised values count as 0),
/// Pa.
pub fn compare_pressure(sx: &[f64], sp: &[f64], dx: &[f64], dp: &[f64]) -> f64 {
    let n = dx.len().max(1) as f64;
    (dx.iter()
        .zip(dp)
        .map(|(&x, &p)| (interpolate(sx, sp, x) - p.max(0.0)).powi(2))
        .sum::<f64>()
        / n)
        .sqrt()
}

/// Mean of the film over `|x| <= 0.3a` of a profile whose dimple is far away: the plateau, m.
pub fn plateau(x: &[f64], h: &[f64], a: f64) -> f64 {
    let v: Vec<f64> = x
        .iter()
        .zip(h)
        .filter(|(x, _)| x.abs() <= 0.3 * a)
        .map(|(_, h)| *h)
        .collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimple_shape() {
        let (r, d) = (15.5e-6, 7e-6);
        assert!((dimple(0.0, r, d, false) - d).abs() < 1e-18);
        // d/2 at r = 0.545 R (case README), zero at 1.2 R, rim -0.01735 d at 1.44 R.
        assert!((dimple(0.545 * r, r, d, false) / d - 0.5).abs() < 0.01);
        assert!(dimple(1.2 * r, r, d, false).abs() < 1e-20);
        assert!((dimple(1.44 * r, r, d, false) / d + 0.01735).abs() < 2e-4);
        assert_eq!(dimple(1.44 * r, r, d, true), 0.0);
    }

    #[test]
    fn interpolation_and_metrics() {
        let x = [0.0, 1.0, 2.0];
        let v = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&x, &v, 1.5), 20.0);
        assert_eq!(interpolate(&x, &v, -1.0), 0.0);
        assert_eq!(interpolate(&x, &v, 3.0), 30.0);
        // A constant offset of 5 nm gives RMS = bias = 5 nm.
        let sx: Vec<f64> = (0..100).map(|i| (i as f64 - 50.0) * 4e-6).collect();
        let sh: Vec<f64> = sx.iter().map(|_| 205e-9).collect();
        let dx = vec![-100e-6, 0.0, 100e-6, 150e-6];
        let dh = vec![200e-9, 200e-9, 200e-9, 200e-9];
        let c = compare_film(&sx, &sh, &dx, &dh);
        assert_eq!(c.points, 3);
        assert!((c.rms - 5e-9).abs() < 1e-15 && (c.bias - 5e-9).abs() < 1e-15);
    }
}
