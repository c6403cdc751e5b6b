//! [`validate`]: range checks of every numeric field and the cross-field conditions.

use super::involute::{self, PairGeometry};
use super::ranges::{check, check_as, check_opt, check_pair, field_range};
use super::sections::*;
use super::texture_section::TextureSection;
use super::{CENTER_DISTANCE_TOLERANCE, Problem, missing};
use crate::error::{CimtError, Result};
use crate::lubrication::area::Cavitation;
use crate::texture::TextureSpec;

/// Relative tolerance of the consistency of a redundant pair (z and alpha, S0 and beta).
const REDUNDANT_PAIR_TOLERANCE: f64 = 1e-3;

pub(super) fn validate(p: &Problem) -> Result<()> {
    let contact_problem = p.contact.is_some();
    if !contact_problem {
        let why = "for a gear problem (a problem without [contact])";
        p.gear.as_ref().ok_or_else(|| missing("gear", why))?;
        p.material
            .as_ref()
            .ok_or_else(|| missing("material", why))?;
        p.inertia.as_ref().ok_or_else(|| missing("inertia", why))?;
        p.support.as_ref().ok_or_else(|| missing("support", why))?;
        p.operating
            .as_ref()
            .ok_or_else(|| missing("operating", why))?;
    }
    if let Some(g) = &p.gear {
        gear(g)?;
    }
    if let Some(m) = &p.material {
        material(m)?;
    }
    if let Some(i) = &p.inertia {
        check_pair("inertia.mass", i.mass)?;
        check_pair("inertia.moment_of_inertia", i.moment_of_inertia)?;
    }
    if let Some(s) = &p.support {
        per_gear("support.stiffness_x", &s.stiffness_x)?;
        per_gear("support.stiffness_y", &s.stiffness_y)?;
        per_gear("support.damping_x", &s.damping_x)?;
        per_gear("support.damping_y", &s.damping_y)?;
    }
    if let Some(o) = &p.operating {
        check("operating.torque", o.torque)?;
        check("operating.speed_rpm", o.speed_rpm)?;
        check("operating.transmission_error", o.transmission_error)?;
    }
    lubricant(&p.lubricant)?;
    texture(&p.texture)?;
    solver(&p.solver)?;
    let point = p.contact.as_ref().map(|c| c.kind) == Some(ContactKind::Point);
    if p.solver.cavitation == Some(Cavitation::MassConserving)
        && p.solver.model == Model::Line
        && !point
    {
        return Err(CimtError::invalid(
            "solver.cavitation",
            "mass-conserving",
            "is solved by the strip and point models only: set solver.model = \"strip\" (or \
             cavitation = \"reynolds\" for the line model)",
        ));
    }
    if p.solver.texture_motion == TextureMotion::Moving && p.solver.model == Model::Strip {
        return Err(CimtError::invalid(
            "solver.texture_motion",
            "moving",
            "is solved by the line model only: set solver.model = \"line\" (or texture_motion \
             = \"stationary\" for the strip model)",
        ));
    }
    if let Some(c) = &p.contact {
        check("contact.radius", c.radius)?;
        check("contact.load", c.load)?;
        check("contact.entrainment_speed", c.entrainment_speed)?;
        check("contact.slide_roll_ratio", c.slide_roll_ratio)?;
        check_opt("contact.reduced_modulus", c.reduced_modulus)?;
        if p.material.is_none() && c.reduced_modulus.is_none() {
            return Err(missing(
                "material",
                "when contact.reduced_modulus is not given",
            ));
        }
        if p.material.is_none() && !p.solver.isothermal {
            return Err(missing(
                "material",
                "for the thermal model (or set solver.isothermal = true)",
            ));
        }
    }
    Ok(())
}

fn per_gear(field: &str, v: &PerGear<f64>) -> Result<()> {
    match v {
        PerGear::Both(x) => check(field, *x),
        PerGear::Each(xs) => check_pair(field, *xs),
    }
}

use super::per_gear::PerGear;

fn material(m: &MaterialSection) -> Result<()> {
    per_gear("material.youngs_modulus", &m.youngs_modulus)?;
    per_gear("material.poisson_ratio", &m.poisson_ratio)?;
    per_gear("material.density", &m.density)?;
    per_gear("material.thermal_conductivity", &m.thermal_conductivity)?;
    per_gear("material.specific_heat", &m.specific_heat)
}

pub(super) fn pair_geometry_of(g: &GearSection) -> Result<PairGeometry> {
    let z = [f64::from(g.teeth[0]), f64::from(g.teeth[1])];
    let alpha = g.pressure_angle_deg.to_radians();
    involute::pair_geometry(
        z,
        g.module,
        alpha,
        g.addendum_coeff,
        g.clearance_coeff,
        g.profile_shift,
    )
    .ok_or_else(|| {
        let x_min = involute::shift_sum_for(z, alpha, 0.0);
        CimtError::invalid(
            "gear.profile_shift",
            format!("{:?}", g.profile_shift),
            format!(
                "the shift sum x1 + x2 = {} admits no working pressure angle \
                 (inv(alpha_w) < 0); it must exceed {x_min:.4}",
                g.profile_shift[0] + g.profile_shift[1]
            ),
        )
    })
}

fn mm(v: f64) -> String {
    format!("{:.6} mm", v * 1e3)
}

fn gear(g: &GearSection) -> Result<()> {
    for (i, &t) in g.teeth.iter().enumerate() {
        check_as("gear.teeth", &format!("gear.teeth[{i}]"), f64::from(t))?;
    }
    check("gear.module", g.module)?;
    check("gear.pressure_angle_deg", g.pressure_angle_deg)?;
    check("gear.face_width", g.face_width)?;
    check("gear.addendum_coeff", g.addendum_coeff)?;
    check("gear.clearance_coeff", g.clearance_coeff)?;
    check_pair("gear.profile_shift", g.profile_shift)?;
    check_opt("gear.center_distance", g.center_distance)?;

    let geo = pair_geometry_of(g)?;
    let z = [f64::from(g.teeth[0]), f64::from(g.teeth[1])];
    let alpha = g.pressure_angle_deg.to_radians();
    if let Some(a_given) = g.center_distance
        && (a_given - geo.a_w).abs() > CENTER_DISTANCE_TOLERANCE
    {
        let a = involute::reference_center_distance(g.module, z);
        let cos_w = a * alpha.cos() / a_given;
        let shifts = format!("[{}, {}]", g.profile_shift[0], g.profile_shift[1]);
        let expected = if cos_w >= 1.0 {
            format!(
                "the stated shifts {shifts} give a_w = {}; no profile shift can reach {}: it \
                 would need cos(alpha_w) = a cos(alpha)/a_w = {cos_w:.4} > 1 (a = m (z1 + z2)/2 \
                 = {}; every involute pair has a_w > a cos(alpha) = {})",
                mm(geo.a_w),
                mm(a_given),
                mm(a),
                mm(a * alpha.cos())
            )
        } else {
            let x_sum = involute::shift_sum_for(z, alpha, cos_w.acos());
            format!(
                "the stated shifts {shifts} give a_w = {} (tolerance {} mm); this centre \
                 distance needs x1 + x2 = {x_sum:.6}",
                mm(geo.a_w),
                CENTER_DISTANCE_TOLERANCE * 1e3
            )
        };
        return Err(CimtError::invalid(
            "gear.center_distance",
            format!("{a_given} m"),
            expected,
        ));
    }
    for i in 0..2 {
        if geo.tip_thickness[i] <= 0.0 {
            return Err(CimtError::invalid(
                format!("gear.profile_shift[{i}]"),
                g.profile_shift[i],
                format!(
                    "the tooth tip is pointed (tip thickness {:.4} mm <= 0): reduce the shift \
                     or the addendum",
                    geo.tip_thickness[i] * 1e3
                ),
            ));
        }
    }
    for i in 0..2 {
        // The tip of gear i reaches along the line of action past the tangent point of the
        // mate: it would meet the mating flank below its base circle (involute interference).
        if geo.approach[i] > geo.tangent[1 - i] {
            return Err(CimtError::invalid(
                "gear.addendum_coeff",
                g.addendum_coeff,
                format!(
                    "the tip of {} interferes with the mating flank below its base circle \
                     (involute interference); reduce the addendum or shift the mate positively",
                    ["the pinion", "the gear"][i]
                ),
            ));
        }
        if geo.clearance[i] < 0.0 {
            return Err(CimtError::invalid(
                "gear.clearance_coeff",
                g.clearance_coeff,
                format!(
                    "the tip of {} hits the mating root (radial clearance {:.4} mm < 0) at \
                     a_w = {}",
                    ["the pinion", "the gear"][i],
                    geo.clearance[i] * 1e3,
                    mm(geo.a_w)
                ),
            ));
        }
    }
    if geo.contact_ratio.is_nan() || geo.contact_ratio < 1.0 {
        return Err(CimtError::invalid(
            "gear.contact_ratio",
            format!("{:.4}", geo.contact_ratio),
            "the transverse contact ratio derived from teeth, module, pressure angle, addendum \
             and shifts must be >= 1 (continuous meshing)",
        ));
    }
    Ok(())
}

/// Checks a value derived from a given one against the derived field's range; the error names
/// the given field.
fn derived(given: (&str, f64), implied: (&str, f64)) -> Result<()> {
    let range = field_range(implied.0).map(|r| (r.contains(implied.1), r));
    match range {
        Some((true, _)) => Ok(()),
        Some((false, r)) => Err(CimtError::invalid(
            given.0,
            given.1,
            format!(
                "implies {} = {:.6e}, outside its {} {}",
                implied.0,
                implied.1,
                r.describe(),
                "(Roelands relations: z = alpha p0/(ln eta0 + 9.67), \
                 S0 = beta (T0 - 138)/(ln eta0 + 9.67))"
            ),
        )),
        None => check(implied.0, implied.1),
    }
}

fn consistent(a: f64, b: f64) -> bool {
    (a - b).abs() <= REDUNDANT_PAIR_TOLERANCE * a.abs().max(b.abs())
}

fn lubricant(l: &LubricantSection) -> Result<()> {
    check("lubricant.viscosity", l.viscosity)?;
    check_opt("lubricant.roelands_z", l.roelands_z)?;
    check_opt(
        "lubricant.pressure_viscosity_coeff",
        l.pressure_viscosity_coeff,
    )?;
    check("lubricant.roelands_p0", l.roelands_p0)?;
    check("lubricant.density", l.density)?;
    check("lubricant.density_c1", l.density_c1)?;
    check("lubricant.density_c2", l.density_c2)?;
    check("lubricant.eyring_stress", l.eyring_stress)?;
    check("lubricant.temperature", l.temperature)?;
    check_opt(
        "lubricant.temperature_viscosity_coeff",
        l.temperature_viscosity_coeff,
    )?;
    check_opt("lubricant.roelands_s0", l.roelands_s0)?;
    check("lubricant.thermal_conductivity", l.thermal_conductivity)?;
    check("lubricant.specific_heat", l.specific_heat)?;
    check_opt("lubricant.limiting_shear_coeff", l.limiting_shear_coeff)?;
    check_opt("lubricant.limiting_shear_stress", l.limiting_shear_stress)?;
    check("lubricant.scuffing_temperature", l.scuffing_temperature)?;
    check("lubricant.boundary_friction", l.boundary_friction)?;

    match (l.roelands_z, l.pressure_viscosity_coeff) {
        (None, None) => {
            return Err(CimtError::invalid(
                "lubricant.roelands_z",
                "(missing)",
                "give lubricant.roelands_z or lubricant.pressure_viscosity_coeff",
            ));
        }
        (Some(z), Some(a)) => {
            let implied = z * l.roelands_scale() / l.roelands_p0;
            if !consistent(a, implied) {
                return Err(CimtError::invalid(
                    "lubricant.pressure_viscosity_coeff",
                    a,
                    format!(
                        "must agree within 0.1 % with roelands_z = {z}, which implies alpha = \
                         z (ln eta0 + 9.67)/p0 = {implied:.6e} 1/Pa; give only one of the two"
                    ),
                ));
            }
        }
        (Some(z), None) => derived(
            ("lubricant.roelands_z", z),
            (
                "lubricant.pressure_viscosity_coeff",
                l.pressure_viscosity_coeff(),
            ),
        )?,
        (None, Some(a)) => derived(
            ("lubricant.pressure_viscosity_coeff", a),
            ("lubricant.roelands_z", l.roelands_z()),
        )?,
    }
    match (l.roelands_s0, l.temperature_viscosity_coeff) {
        (Some(s0), Some(beta)) => {
            let implied = s0 * l.roelands_scale() / (l.temperature - 138.0);
            if !consistent(beta, implied) {
                return Err(CimtError::invalid(
                    "lubricant.temperature_viscosity_coeff",
                    beta,
                    format!(
                        "must agree within 0.1 % with roelands_s0 = {s0}, which implies beta = \
                         S0 (ln eta0 + 9.67)/(T0 - 138) = {implied:.6e} 1/K; give only one of \
                         the two"
                    ),
                ));
            }
        }
        (Some(s0), None) => derived(
            ("lubricant.roelands_s0", s0),
            (
                "lubricant.temperature_viscosity_coeff",
                l.temperature_viscosity_coeff(),
            ),
        )?,
        (None, _) => derived(
            (
                "lubricant.temperature_viscosity_coeff",
                l.temperature_viscosity_coeff(),
            ),
            ("lubricant.roelands_s0", l.roelands_s0()),
        )?,
    }
    if l.scuffing_temperature <= l.temperature {
        return Err(CimtError::invalid(
            "lubricant.scuffing_temperature",
            l.scuffing_temperature,
            format!("must exceed lubricant.temperature = {} K", l.temperature),
        ));
    }
    Ok(())
}

fn texture(t: &TextureSection) -> Result<()> {
    use TextureSpec as T;
    let lt = |a: &str, va: f64, b: &str, vb: f64| -> Result<()> {
        if va < vb {
            Ok(())
        } else {
            Err(CimtError::invalid(
                format!("texture.{a}"),
                va,
                format!("must be smaller than texture.{b} = {vb}"),
            ))
        }
    };
    match &t.spec {
        T::Smooth => Ok(()),
        T::MourierDimple {
            radius,
            depth,
            center_x,
            center_y,
            ..
        } => {
            check("texture.radius", *radius)?;
            check("texture.depth", *depth)?;
            check("texture.center_x", *center_x)?;
            check("texture.center_y", *center_y)
        }
        T::Random { rq, wavelength }
        | T::Sine { rq, wavelength }
        | T::SemiEllipse { rq, wavelength } => {
            check("texture.rq", *rq)?;
            check("texture.wavelength", *wavelength)
        }
        T::Dimples {
            diameter,
            depth,
            density,
            rq,
            ..
        } => {
            check("texture.diameter", *diameter)?;
            check("texture.depth", *depth)?;
            check("texture.density", *density)?;
            check_opt("texture.rq", *rq)
        }
        T::EllipticDimples {
            major,
            minor,
            angle_deg,
            depth,
            density,
            rq,
            ..
        } => {
            check("texture.major", *major)?;
            check("texture.minor", *minor)?;
            check("texture.angle_deg", *angle_deg)?;
            check("texture.depth", *depth)?;
            check("texture.density", *density)?;
            check_opt("texture.rq", *rq)?;
            if minor > major {
                return Err(CimtError::invalid(
                    "texture.minor",
                    minor,
                    format!("must not exceed texture.major = {major}"),
                ));
            }
            Ok(())
        }
        T::Grooves {
            width,
            depth,
            pitch,
            angle_deg,
            rq,
        }
        | T::Chevrons {
            width,
            depth,
            pitch,
            angle_deg,
            rq,
        } => {
            check("texture.width", *width)?;
            check("texture.depth", *depth)?;
            check("texture.pitch", *pitch)?;
            check("texture.angle_deg", *angle_deg)?;
            check_opt("texture.rq", *rq)?;
            lt("width", *width, "pitch", *pitch)
        }
        T::FractalWm {
            rq,
            fractal_dimension,
            gamma,
            ridges,
            wavelength,
        } => {
            check("texture.rq", *rq)?;
            check("texture.fractal_dimension", *fractal_dimension)?;
            check_opt("texture.gamma", *gamma)?;
            check_opt("texture.ridges", ridges.map(|r| r as f64))?;
            check_opt("texture.wavelength", *wavelength)
        }
        T::SelfAffine {
            rq,
            hurst,
            rolloff_wavelength,
            long_cutoff,
            short_cutoff,
        } => {
            check("texture.rq", *rq)?;
            check("texture.hurst", *hurst)?;
            check_opt("texture.rolloff_wavelength", *rolloff_wavelength)?;
            check_opt("texture.long_cutoff", *long_cutoff)?;
            check_opt("texture.short_cutoff", *short_cutoff)?;
            if let (Some(s), Some(r)) = (short_cutoff, rolloff_wavelength) {
                lt("short_cutoff", *s, "rolloff_wavelength", *r)?;
            }
            if let (Some(s), Some(l)) = (short_cutoff, long_cutoff) {
                lt("short_cutoff", *s, "long_cutoff", *l)?;
            }
            if let (Some(r), Some(l)) = (rolloff_wavelength, long_cutoff)
                && r > l
            {
                return Err(CimtError::invalid(
                    "texture.rolloff_wavelength",
                    r,
                    format!("must not exceed texture.long_cutoff = {l}"),
                ));
            }
            Ok(())
        }
        T::Sierpinski { level, depth, rq } => {
            check("texture.level", f64::from(*level))?;
            check("texture.depth", *depth)?;
            check_opt("texture.rq", *rq)
        }
    }
}

fn solver(s: &SolverSection) -> Result<()> {
    let n = |v: usize| v as f64;
    if let Some(nx) = s.nx {
        check("solver.nx", n(nx))?;
    }
    if let Some(ny) = s.ny {
        check("solver.ny", n(ny))?;
    }
    check("solver.domain_inlet", s.domain_inlet)?;
    check("solver.domain_outlet", s.domain_outlet)?;
    check("solver.strip_periods", n(s.strip_periods))?;
    if let Some(v) = s.pressure_tolerance {
        check("solver.pressure_tolerance", v)?;
    }
    if let Some(v) = s.load_tolerance {
        check("solver.load_tolerance", v)?;
    }
    if let Some(v) = s.ehl_max_iterations {
        check("solver.ehl_max_iterations", n(v))?;
    }
    check("solver.coupling_tolerance", s.coupling_tolerance)?;
    check("solver.max_iterations", n(s.max_iterations))?;
    check("solver.reuse_load_change", s.reuse_load_change)?;
    check("solver.steps_per_mesh_period", n(s.steps_per_mesh_period))?;
    check("solver.mesh_periods", n(s.mesh_periods))?;
    check("solver.transient_periods", n(s.transient_periods))?;
    check("solver.ehl_positions", n(s.ehl_positions))?;
    check_opt("solver.mesh_damping_ratio", s.mesh_damping_ratio)?;
    if s.transient_periods >= s.mesh_periods {
        return Err(CimtError::invalid(
            "solver.transient_periods",
            s.transient_periods,
            format!(
                "must be smaller than solver.mesh_periods = {} (some periods must remain for \
                 the steady state)",
                s.mesh_periods
            ),
        ));
    }
    Ok(())
}

pub(super) fn warnings(p: &Problem) -> Vec<String> {
    let mut out = Vec::new();
    let Some(g) = &p.gear else {
        return out;
    };
    let Ok(geo) = pair_geometry_of(g) else {
        return out;
    };
    for i in 0..2 {
        let name = ["pinion", "gear"][i];
        if g.profile_shift[i] < geo.min_shift_no_undercut[i] - 1e-12 {
            out.push(format!(
                "gear.profile_shift[{i}] = {}: the {name} is undercut by a rack cutter \
                 (no undercut needs x >= {:.4})",
                g.profile_shift[i], geo.min_shift_no_undercut[i]
            ));
        }
        if geo.tip_thickness[i] < 0.25 * g.module {
            out.push(format!(
                "the {name} tip is thin: {:.4} mm < 0.25 m = {:.4} mm",
                geo.tip_thickness[i] * 1e3,
                0.25 * g.module * 1e3
            ));
        }
    }
    out
}
