//! Linear manufacturing constraints `sum_j c_j x_j <= b` on the physical design values (plan
//! `[constraints]`: minimum feature size, maximum depth-to-diameter ratio, density range, and
//! generic `[[constraints.linear]]`), their margins, and the clarabel feasibility check of a
//! constraint set over the variable bounds.
//!
//! A constraint *applies* to a pattern when each of its fields is either a variable active for
//! that pattern or a numeric fixed field (`[space.fixed]`, folded into the right-hand side).
//! Values of fields that come only from the base problem file are not known to the plan and are
//! not constrained.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
};

use crate::error::{CimtError, Result};
use crate::optimize::space::{Design, DesignSpace};

/// One linear constraint `sum coefficients[j].1 * x[coefficients[j].0] <= upper` in physical
/// units of the fields (e.g. m for texture lengths).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearConstraint {
    /// Name, used as the margin's column (e.g. `min_feature_size:texture.diameter`, `linear_1`).
    pub name: String,
    /// `(field, coefficient)`.
    pub coefficients: Vec<(String, f64)>,
    /// Right-hand side b.
    pub upper: f64,
}

/// A linear constraint restricted to one pattern, in the coordinates of its active variables:
/// `sum a[k] x_k <= b` with `x_k` the physical value of active variable `k` (fixed fields
/// folded into `b`).
#[derive(Debug, Clone, PartialEq)]
pub struct BoundConstraint {
    /// Name of the source constraint.
    pub name: String,
    /// Coefficients over the active variables of the pattern.
    pub a: Vec<f64>,
    /// Right-hand side with fixed fields folded in.
    pub b: f64,
    /// Scale for a dimensionless violation: `sum |a_k| (upper_k - lower_k)` (or `|b|`, or 1).
    pub scale: f64,
}

impl BoundConstraint {
    /// Margin `b - a . x` at the physical values `x` of the active variables (>= 0 feasible).
    pub fn margin(&self, x: &[f64]) -> f64 {
        self.b - self.a.iter().zip(x).map(|(a, x)| a * x).sum::<f64>()
    }
}

/// Numeric fixed fields of the space, flattened to dotted names.
fn fixed_values(space: &DesignSpace) -> Vec<(String, f64)> {
    let mut flat = Vec::new();
    crate::problem::overrides::flatten("", &space.fixed, &mut flat);
    flat.into_iter()
        .filter_map(|(n, v)| match v {
            toml::Value::Float(f) => Some((n, f)),
            toml::Value::Integer(i) => Some((n, i as f64)),
            _ => None,
        })
        .collect()
}

/// The constraints of `set` that apply to `pattern`, over its active variables.
pub fn bind(
    space: &DesignSpace,
    set: &[LinearConstraint],
    pattern: Option<&str>,
) -> Vec<BoundConstraint> {
    let active = space.active(pattern);
    let fixed = fixed_values(space);
    let mut out = Vec::new();
    'outer: for c in set {
        let mut a = vec![0.0; active.len()];
        let mut b = c.upper;
        for (field, coef) in &c.coefficients {
            if let Some(k) = active
                .iter()
                .position(|&i| space.variables[i].name == *field)
            {
                a[k] += coef;
            } else if let Some((_, v)) = fixed.iter().find(|(n, _)| n == field) {
                b -= coef * v;
            } else {
                continue 'outer;
            }
        }
        let scale: f64 = a
            .iter()
            .zip(&active)
            .map(|(ak, &i)| ak.abs() * (space.variables[i].upper - space.variables[i].lower))
            .sum();
        let scale = if scale > 0.0 {
            scale
        } else if b != 0.0 {
            b.abs()
        } else {
            1.0
        };
        out.push(BoundConstraint {
            name: c.name.clone(),
            a,
            b,
            scale,
        });
    }
    out
}

/// Margins of every applicable constraint at `design`, by name.
pub fn margins(
    space: &DesignSpace,
    set: &[LinearConstraint],
    design: &Design,
) -> Vec<(String, f64)> {
    let active = space.active(design.pattern.as_deref());
    let x: Vec<f64> = active
        .iter()
        .map(|&i| {
            design
                .value(&space.variables[i].name)
                .unwrap_or(space.variables[i].lower)
        })
        .collect();
    bind(space, set, design.pattern.as_deref())
        .iter()
        .map(|c| (c.name.clone(), c.margin(&x)))
        .collect()
}

/// Builds a clarabel CSC matrix from dense rows.
pub(crate) fn csc_from_rows(rows: &[Vec<f64>], ncols: usize) -> CscMatrix<f64> {
    let (mut i, mut j, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for (r, row) in rows.iter().enumerate() {
        for (c, &x) in row.iter().enumerate() {
            if x != 0.0 {
                i.push(r);
                j.push(c);
                v.push(x);
            }
        }
    }
    CscMatrix::new_from_triplets(rows.len(), ncols, i, j, v)
}

/// Checks with a clarabel LP that the constraints of every pattern admit a point inside the
/// variable bounds. The error names `constraints` and the pattern.
pub fn check_feasible(space: &DesignSpace, set: &[LinearConstraint]) -> Result<()> {
    for pattern in space.pattern_levels() {
        let bound = bind(space, set, pattern.as_deref());
        if bound.is_empty() {
            continue;
        }
        let active = space.active(pattern.as_deref());
        let n = active.len();
        // Variables u in [0, 1]^n with x = lower + u (upper - lower), scaled rows.
        let mut rows = Vec::new();
        let mut rhs = Vec::new();
        for c in &bound {
            let mut row = vec![0.0; n];
            let mut b = c.b;
            for (k, &i) in active.iter().enumerate() {
                let v = &space.variables[i];
                row[k] = c.a[k] * (v.upper - v.lower) / c.scale;
                b -= c.a[k] * v.lower;
            }
            if n == 0 {
                if b < 0.0 {
                    return Err(infeasible(&pattern, &bound));
                }
                continue;
            }
            rows.push(row);
            rhs.push(b / c.scale);
        }
        if n == 0 {
            continue;
        }
        for k in 0..n {
            let mut up = vec![0.0; n];
            up[k] = 1.0;
            rows.push(up);
            rhs.push(1.0);
            let mut lo = vec![0.0; n];
            lo[k] = -1.0;
            rows.push(lo);
            rhs.push(0.0);
        }
        let p = CscMatrix::new_from_triplets(n, n, vec![], vec![], vec![]);
        let q = vec![0.0; n];
        let a = csc_from_rows(&rows, n);
        let cones: [SupportedConeT<f64>; 1] = [NonnegativeConeT(rows.len())];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .expect("valid clarabel settings");
        let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).map_err(|e| {
            CimtError::invalid(
                "constraints",
                format!("{e}"),
                "a well-formed constraint set",
            )
        })?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            _ => return Err(infeasible(&pattern, &bound)),
        }
    }
    Ok(())
}

fn infeasible(pattern: &Option<String>, bound: &[BoundConstraint]) -> CimtError {
    let names: Vec<&str> = bound.iter().map(|c| c.name.as_str()).collect();
    CimtError::invalid(
        "constraints",
        format!("[{}]", names.join(", ")),
        format!(
            "a constraint set that some design inside the variable bounds satisfies{}; \
             these constraints exclude every point of the space",
            pattern
                .as_ref()
                .map(|p| format!(" (pattern {p})"))
                .unwrap_or_default()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::space::Variable;

    fn space() -> DesignSpace {
        DesignSpace {
            variables: vec![
                Variable {
                    name: "x".into(),
                    lower: 0.0,
                    upper: 2.0,
                    log_scale: false,
                    integer: false,
                },
                Variable {
                    name: "y".into(),
                    lower: 0.0,
                    upper: 3.0,
                    log_scale: false,
                    integer: false,
                },
            ],
            patterns: vec![],
            fixed: toml::from_str("z = 1.0").unwrap(),
        }
    }

    fn sum_le(upper: f64) -> LinearConstraint {
        LinearConstraint {
            name: "sum".into(),
            coefficients: vec![("x".into(), 1.0), ("y".into(), 1.0), ("z".into(), 1.0)],
            upper,
        }
    }

    #[test]
    fn margins_fold_fixed_fields() {
        let d = Design {
            pattern: None,
            values: vec![("x".into(), 0.5), ("y".into(), 1.0)],
        };
        let m = margins(&space(), &[sum_le(3.0)], &d);
        assert_eq!(m, vec![("sum".to_string(), 0.5)]);
    }

    #[test]
    fn feasibility_lp_accepts_and_rejects() {
        check_feasible(&space(), &[sum_le(1.0)]).unwrap(); // x = y = 0 touches it
        let e = check_feasible(&space(), &[sum_le(0.5)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`constraints`") && e.contains("sum"), "{e}");
        let ge = LinearConstraint {
            name: "x_ge_1.5".into(),
            coefficients: vec![("x".into(), -1.0)],
            upper: -1.5,
        };
        check_feasible(&space(), std::slice::from_ref(&ge)).unwrap();
        assert!(check_feasible(&space(), &[ge, sum_le(2.0)]).is_err());
    }
}
