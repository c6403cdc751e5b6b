//! The `mourier-dimple` texture pattern (the single dimple of Mourier et al., Tribol. Int. 39
//! (2006) 1745) and `problems/ball-on-disc-mourier-dimple.toml`: the pattern is the reference's
//! profile, and `cimt ehl FILE --transient` marches the same film as the reference march of
//! `cimt::lubrication::mourier2006::run_group` (one code path for the command line and the
//! published comparison).

use std::path::Path;

use cimt::lubrication::area::Cavitation;
use cimt::lubrication::line::CouetteScheme;
use cimt::lubrication::mourier2006::{self, Group, RunSettings};
use cimt::problem::Problem;
use cimt::run::ehl::{EhlFields, EhlOptions, run_ehl};
use cimt::texture::TextureSpec;

const FILE: &str = "problems/ball-on-disc-mourier-dimple.toml";

fn shipped() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(FILE)).unwrap()
}

/// The generated map is minus the reference's depth profile at every point of a grid placed
/// by its origin, and the untruncated profile's rim at s = 1.2 stands 0.017346 d above the
/// plateau (d cos(0.6 pi) exp(-2.88) = -0.0173463 d, from the formula by hand).
#[test]
fn mourier_dimple_pattern_is_the_reference_profile() {
    let (radius, depth, xc, yc) = (15.5e-6, 7e-6, -21e-6, 4e-6);
    let spec = |truncate| TextureSpec::MourierDimple {
        radius,
        depth,
        center_x: xc,
        center_y: yc,
        truncate,
    };
    let (nx, ny, dx, dy, origin) = (61, 41, 1.5e-6, 2e-6, [-60e-6, -40e-6]);
    for truncate in [false, true] {
        let map = spec(truncate)
            .generate_at(nx, ny, dx, dy, 1, origin)
            .unwrap();
        let mut worst: f64 = 0.0;
        for j in 0..ny {
            for i in 0..nx {
                let x = origin[0] + i as f64 * dx - xc;
                let y = origin[1] + j as f64 * dy - yc;
                let want = -mourier2006::dimple((x * x + y * y).sqrt(), radius, depth, truncate);
                worst = worst.max((map.heights[j * nx + i] - want).abs());
            }
        }
        assert!(worst <= 1e-20, "truncate {truncate}: {worst}");
        // The centre (a grid point: i = 26, j = 22) is the deepest point, at -d.
        let min = map.heights.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!((min + depth).abs() <= 1e-20, "{min}");
        assert_eq!(map.heights[22 * nx + 26], min);
    }
    let rim = -mourier2006::dimple(1.44 * radius, radius, depth, false) / depth;
    assert!((rim - 0.0173463).abs() < 1e-6, "rim {rim}");
    assert_eq!(mourier2006::dimple(1.44 * radius, radius, depth, true), 0.0);
    // Bad input names the field.
    let e = TextureSpec::MourierDimple {
        radius: 1e-6,
        depth,
        center_x: 0.0,
        center_y: 0.0,
        truncate: false,
    }
    .generate(8, 8, 1e-6, 1e-6, 1)
    .unwrap_err()
    .to_string();
    assert!(e.contains("radius") && e.contains("2 grid steps"), "{e}");
}

/// `cimt ehl FILE --transient` on the shipped dimple problem, coarsened (65 x 65 nodes, a
/// 30 um dimple so that 65 nodes resolve it, its centre at the grid's first column) marches
/// the film of the reference march `run_group` with the same dimple, scheme (the limited
/// one, which the JSON names) and cavitation:
/// the centre-line film of the last step (the dimple at the outlet, its wake in the contact)
/// agrees to 1e-9 of the central film. The window is one domain transit, 64 steps.
#[test]
fn dimple_window_from_the_command_line_is_the_reference_march() {
    let (radius, depth, nodes) = (30e-6, 175e-9, 65);
    let c = mourier2006::contact(0.09, 0.0);
    let a = c.hertz_scales().unwrap().0;
    let x0 = -3.0 * a;
    let text = shipped()
        .replace("radius = 15.5e-6", &format!("radius = {radius:e}"))
        .replace("center_x = -409.5e-6", &format!("center_x = {x0:e}"));
    let problem = Problem::from_toml_str(&text).unwrap();
    let run = run_ehl(
        &problem,
        &EhlOptions {
            transient: true,
            nx: Some(nodes),
            ny: Some(nodes),
            ..EhlOptions::new()
        },
    )
    .unwrap();
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let json = serde_json::to_value(&run.report).unwrap();
    assert_eq!(json["couette"], "limited", "a textured JFO contact");
    let EhlFields::Area(sol, _) = &run.fields else {
        panic!("area fields expected")
    };
    let (_, film) = sol.row(sol.row_near(0.0));

    let group = Group {
        id: "test".into(),
        measured: false,
        srr: 0.0,
        u_mean: 0.09,
        u_ball: 0.09,
        radius,
        depth,
        snapshots: vec![],
    };
    let dx = 6.0 * a / (nodes - 1) as f64;
    // run_group marches until the dimple is 2 steps past `last_x`: 62 + 2 = 64 steps.
    let settings = RunSettings {
        nodes,
        cut: false,
        couette: CouetteScheme::Limited,
        cavitation: Cavitation::MassConserving,
    };
    let reference = mourier2006::run_group(&group, &settings, x0 + 61.5 * dx, |_, _| {}).unwrap();
    assert_eq!(reference.film.len(), 65, "the start and 64 steps");
    let last = reference.film.last().unwrap();
    let hc = film[film.len() / 2];
    let worst = film
        .iter()
        .zip(last)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-9 * hc,
        "film differs by {worst:e} m (h_c {hc:e} m)"
    );
    // And the dimple did pass: the film is not the smooth one's.
    assert!(reference.converged);
}

/// The deep dimple (7 µm, SRR 0) against the measured film of Mourier et al. (2006), by the
/// case's protocol (`data/mourier-2006/`), with the model the command line uses for it (JFO
/// cavitation, the limited Couette term) on 129² nodes, the dimple cut off at 1.2 R.
///
/// The tolerances are what this grid reaches, not the published agreement: on 129² the film
/// RMS is 7.6 nm before the dimple arrives (snapshot 1), 138.6 nm at snapshot 3 and 92.0 nm
/// at snapshot 4, and 257² halves the last two (docs/mourier-2006.md: the comparison is
/// grid-limited). Each bound is the 129² value plus 8 to 12 %, so a change of the cavitation
/// or of the Couette term fails it: the Reynolds condition gives 222 and 212 nm there, the
/// plain second-order term does not march through the dimple at all. About 2.5 min (70 of
/// the run's 85 steps).
#[test]
fn deep_dimple_film_against_the_measured_film() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mourier-2006");
    let groups = mourier2006::load_case(&data).unwrap();
    let group = groups.iter().find(|g| g.id == "ssr0_exp").unwrap();
    let snapshot = |n: usize| group.snapshots.iter().find(|s| s.number == n).unwrap();
    let settings = RunSettings {
        nodes: 129,
        cut: true,
        couette: CouetteScheme::Limited,
        cavitation: Cavitation::MassConserving,
    };
    let hist =
        mourier2006::run_group(group, &settings, snapshot(4).dimple_x + 5e-6, |_, _| {}).unwrap();
    assert!(hist.converged, "every step must converge");
    assert!(
        hist.mass_balance_error <= 1e-9,
        "mass balance {:e}",
        hist.mass_balance_error
    );
    for (n, bound_nm) in [(1, 8.5), (3, 150.0), (4, 100.0)] {
        let s = snapshot(n);
        let (h, _) = hist.at(s.dimple_x).unwrap();
        let (dx, dh) = mourier2006::read_profile(&s.film_file, 1e-9).unwrap();
        let rms_nm = mourier2006::compare_film(&hist.x, &h, &dx, &dh).rms * 1e9;
        assert!(
            rms_nm <= bound_nm,
            "snapshot {n}: film RMS {rms_nm:.1} nm against the measured film (bound {bound_nm} nm)"
        );
    }
}
