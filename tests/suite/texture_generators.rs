//! Texture generators: Rq scaling, determinism, spectra, fractal dimension, feature densities and
//! validation errors.

use std::f64::consts::{PI, TAU};

use cimt::CimtError;
use cimt::texture::{
    DimpleProfile, Layout, Surface, TextureSpec, areal_stats, random_correlation_length,
};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

fn field_of(e: CimtError) -> String {
    match e {
        CimtError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other}"),
    }
}

fn all_with_rq() -> Vec<TextureSpec> {
    let rq = 0.7e-6;
    vec![
        TextureSpec::Random {
            rq,
            wavelength: 20e-6,
        },
        TextureSpec::Sine {
            rq,
            wavelength: 20e-6,
        },
        TextureSpec::SemiEllipse {
            rq,
            wavelength: 20e-6,
        },
        TextureSpec::Dimples {
            diameter: 12e-6,
            depth: 2e-6,
            density: 0.2,
            layout: Layout::Hexagonal,
            profile: DimpleProfile::Spherical,
            rq: Some(rq),
        },
        TextureSpec::EllipticDimples {
            major: 16e-6,
            minor: 8e-6,
            angle_deg: 30.0,
            depth: 2e-6,
            density: 0.15,
            layout: Layout::Square,
            profile: DimpleProfile::Conical,
            rq: Some(rq),
        },
        TextureSpec::Grooves {
            width: 6e-6,
            depth: 1e-6,
            pitch: 25e-6,
            angle_deg: 20.0,
            rq: Some(rq),
        },
        TextureSpec::Chevrons {
            width: 6e-6,
            depth: 1e-6,
            pitch: 30e-6,
            angle_deg: 30.0,
            rq: Some(rq),
        },
        TextureSpec::FractalWm {
            rq,
            fractal_dimension: 2.4,
            gamma: None,
            ridges: None,
            wavelength: None,
        },
        TextureSpec::SelfAffine {
            rq,
            hurst: 0.7,
            rolloff_wavelength: Some(40e-6),
            long_cutoff: None,
            short_cutoff: None,
        },
        TextureSpec::Sierpinski {
            level: 3,
            depth: 1e-6,
            rq: Some(rq),
        },
    ]
}

#[test]
fn every_generator_with_rq_hits_it_exactly() {
    for spec in all_with_rq() {
        let rq = match spec {
            TextureSpec::Random { rq, .. }
            | TextureSpec::Sine { rq, .. }
            | TextureSpec::SemiEllipse { rq, .. }
            | TextureSpec::FractalWm { rq, .. }
            | TextureSpec::SelfAffine { rq, .. } => rq,
            TextureSpec::Dimples { rq, .. }
            | TextureSpec::EllipticDimples { rq, .. }
            | TextureSpec::Grooves { rq, .. }
            | TextureSpec::Chevrons { rq, .. }
            | TextureSpec::Sierpinski { rq, .. } => rq.unwrap(),
            TextureSpec::Smooth | TextureSpec::MourierDimple { .. } => unreachable!(),
        };
        for &(nx, ny) in &[(162usize, 81usize), (243, 1)] {
            let s = spec.generate(nx, ny, 0.5e-6, 0.5e-6, 42).unwrap();
            assert_eq!((s.nx, s.ny, s.heights.len()), (nx, ny, nx * ny));
            let e = rel(s.rms(), rq);
            assert!(e < 1e-12, "{} {nx}x{ny}: Rq error {e:e}", spec.name());
            assert!(
                s.mean().abs() < 1e-12 * rq,
                "{}: mean {}",
                spec.name(),
                s.mean()
            );
        }
    }
}

#[test]
fn same_seed_same_map_other_seed_other_map() {
    for spec in all_with_rq() {
        let a = spec.generate(64, 48, 1e-6, 1e-6, 7).unwrap();
        let b = spec.generate(64, 48, 1e-6, 1e-6, 7).unwrap();
        assert_eq!(a.heights, b.heights, "{} not deterministic", spec.name());
        if matches!(
            spec,
            TextureSpec::Random { .. }
                | TextureSpec::FractalWm { .. }
                | TextureSpec::SelfAffine { .. }
        ) {
            let c = spec.generate(64, 48, 1e-6, 1e-6, 8).unwrap();
            let diff = a
                .heights
                .iter()
                .zip(&c.heights)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(
                diff > 0.1 * a.rms(),
                "{}: seeds 7 and 8 give the same map",
                spec.name()
            );
        }
    }
}

#[test]
fn profile_patterns_are_extruded_in_y() {
    for spec in &all_with_rq()[..3] {
        let s = spec.generate(128, 9, 1e-6, 1e-6, 3).unwrap();
        for j in 1..9 {
            assert_eq!(s.row(j), s.row(0), "{} row {j}", spec.name());
        }
    }
}

/// Case 1 on a long 1-D profile (512 * 512 points, ny = 1): an extruded 512 x 512 map holds only
/// 512 independent samples along x, too few for the moment tolerances, so the statistics are
/// tested on the profile itself.
#[test]
fn random_profile_is_gaussian_with_the_documented_autocorrelation() {
    let (rq, l, dx) = (1.0e-6, 20.0e-6, 1.0e-6);
    let n = 512 * 512;
    let s = TextureSpec::Random { rq, wavelength: l }
        .generate(n, 1, dx, dx, 2022)
        .unwrap();
    let st = areal_stats(&s);
    // Direct (O(N * lags)) circular autocorrelation.
    let h = &s.heights;
    let acf = |k: usize| (0..n).map(|i| h[i] * h[(i + k) % n]).sum::<f64>() / n as f64;
    let a0 = acf(0);
    let target = (-1.0f64).exp();
    let mut prev = 1.0;
    let mut beta_meas = f64::NAN;
    for k in 1..40 {
        let a = acf(k) / a0;
        if a < target {
            let frac = (prev - target) / (prev - a);
            beta_meas = (k as f64 - 1.0 + frac) * dx;
            break;
        }
        prev = a;
    }
    let beta = random_correlation_length(l);
    let sdq = TAU * rq / l;
    eprintln!(
        "random: ssk {:.4}, sku {:.4}, beta {:.4e} vs {:.4e} (rel {:.3}), sdq rel {:.4}",
        st.ssk,
        st.sku,
        beta_meas,
        beta,
        rel(beta_meas, beta),
        rel(st.sdq, sdq)
    );
    assert!(rel(beta, l / (PI * 2f64.sqrt())) < 1e-15);
    assert!(st.ssk.abs() < 0.05, "Ssk {}", st.ssk);
    assert!((st.sku - 3.0).abs() < 0.1, "Sku {}", st.sku);
    assert!(
        rel(beta_meas, beta) < 0.1,
        "ACF 1/e length {beta_meas:e} vs {beta:e}"
    );
    // The definition makes the RMS slope that of the sine with the same Rq and L.
    assert!(rel(st.sdq, sdq) < 0.05, "Sdq {} vs {sdq}", st.sdq);
}

/// Radially averaged PSD `|FFT|^2` of a map in log-spaced bins, computed with a plain complex
/// 2-D FFT (independent of the crate's real FFT plan). Returns (q, C) for non-empty bins.
fn radial_psd(s: &Surface, bins: usize) -> Vec<(f64, f64)> {
    let (nx, ny) = (s.nx, s.ny);
    let mut buf: Vec<Complex64> = s.heights.iter().map(|&h| Complex64::new(h, 0.0)).collect();
    let mut p = FftPlanner::new();
    let fx = p.plan_fft_forward(nx);
    let fy = p.plan_fft_forward(ny);
    fx.process(&mut buf);
    let mut col = vec![Complex64::new(0.0, 0.0); ny];
    for i in 0..nx {
        for j in 0..ny {
            col[j] = buf[j * nx + i];
        }
        fy.process(&mut col);
        for j in 0..ny {
            buf[j * nx + i] = col[j];
        }
    }
    let dqx = TAU / (nx as f64 * s.dx);
    let dqy = TAU / (ny as f64 * s.dy);
    let signed = |k: usize, n: usize| {
        if k <= n / 2 {
            k as f64
        } else {
            k as f64 - n as f64
        }
    };
    let qmin = dqx.min(dqy);
    let qmax = (nx as f64 / 2.0 * dqx).hypot(ny as f64 / 2.0 * dqy);
    let mut sum = vec![0.0; bins];
    let mut qs = vec![0.0; bins];
    let mut cnt = vec![0usize; bins];
    for j in 0..ny {
        for i in 0..nx {
            let q = (signed(i, nx) * dqx).hypot(signed(j, ny) * dqy);
            if q < qmin * 0.999 {
                continue;
            }
            let b = (((q / qmin).ln() / (qmax / qmin).ln()) * bins as f64) as usize;
            let b = b.min(bins - 1);
            sum[b] += buf[j * nx + i].norm_sqr();
            qs[b] += q.ln();
            cnt[b] += 1;
        }
    }
    (0..bins)
        .filter(|&b| cnt[b] > 0)
        .map(|b| ((qs[b] / cnt[b] as f64).exp(), sum[b] / cnt[b] as f64))
        .collect()
}

fn fitted_psd_slope(psd: &[(f64, f64)], qlo: f64, qhi: f64) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) = psd
        .iter()
        .filter(|(q, c)| *q > qlo && *q < qhi && *c > 0.0)
        .map(|(q, c)| (q.ln(), c.ln()))
        .unzip();
    assert!(x.len() >= 5, "too few PSD bins in the fit range");
    slope(&x, &y)
}

#[test]
fn self_affine_psd_slope_is_minus_two_one_plus_h() {
    let (n, dx) = (512usize, 0.25e-6);
    let lmap = n as f64 * dx;
    for &h in &[0.3, 0.8] {
        let rolloff = lmap / 8.0;
        let short = 8.0 * dx;
        let s = TextureSpec::SelfAffine {
            rq: 0.5e-6,
            hurst: h,
            rolloff_wavelength: Some(rolloff),
            long_cutoff: None,
            short_cutoff: Some(short),
        }
        .generate(n, n, dx, dx, 11)
        .unwrap();
        let psd = radial_psd(&s, 60);
        let (qr, qs) = (TAU / rolloff, TAU / short);
        let above = fitted_psd_slope(&psd, qr * 1.2, qs / 1.05);
        let below = fitted_psd_slope(&psd, TAU / lmap * 1.5, qr / 1.2);
        let beyond = psd
            .iter()
            .filter(|(q, _)| *q > qs * 1.1)
            .map(|p| p.1)
            .fold(0.0, f64::max);
        eprintln!(
            "self-affine H={h}: slope {above:.4} (want {:.4}), below roll-off {below:.4}",
            -2.0 * (1.0 + h)
        );
        assert!(
            (above + 2.0 * (1.0 + h)).abs() < 0.1,
            "H = {h}: slope {above}"
        );
        assert!(
            below.abs() < 0.1,
            "H = {h}: slope below the roll-off {below}"
        );
        assert!(beyond < 1e-20, "power beyond the short cut-off: {beyond:e}");
    }
}

#[test]
fn self_affine_profile_uses_the_one_dimensional_spectrum() {
    let (n, dx, h) = (1usize << 16, 0.1e-6, 0.6);
    let s = TextureSpec::SelfAffine {
        rq: 0.5e-6,
        hurst: h,
        rolloff_wavelength: None,
        long_cutoff: None,
        short_cutoff: None,
    }
    .generate(n, 1, dx, dx, 5)
    .unwrap();
    let psd = radial_psd(&s, 80);
    let q0 = TAU / (n as f64 * dx);
    let sl = fitted_psd_slope(&psd, q0 * 2.0, PI / dx / 1.05);
    eprintln!(
        "self-affine profile H={h}: slope {sl:.4} (want {:.4})",
        -(1.0 + 2.0 * h)
    );
    assert!((sl + 1.0 + 2.0 * h).abs() < 0.1, "slope {sl}");
}

/// Fractal dimension of a map from the profile structure function
/// `S(tau) = <(z(x + tau) - z(x))^2> ~ tau^(2H)`, `D = 3 - H`, averaged over x and y profiles
/// and fitted over the lags `lo..=hi` grid steps (log-spaced).
fn structure_function_dimension(s: &Surface, lo: usize, hi: usize) -> f64 {
    let (nx, ny) = (s.nx, s.ny);
    let mut lags = vec![];
    let mut k = lo as f64;
    while k <= hi as f64 {
        let l = k.round() as usize;
        if lags.last() != Some(&l) {
            lags.push(l);
        }
        k *= 1.25;
    }
    let (mut x, mut y) = (vec![], vec![]);
    for &l in &lags {
        let mut acc = 0.0;
        let mut cnt = 0usize;
        for j in 0..ny {
            for i in 0..nx - l {
                acc += (s.at(i + l, j) - s.at(i, j)).powi(2);
                cnt += 1;
            }
        }
        for j in 0..ny - l {
            for i in 0..nx {
                acc += (s.at(i, j + l) - s.at(i, j)).powi(2);
                cnt += 1;
            }
        }
        x.push((l as f64).ln());
        y.push((acc / cnt as f64).ln());
    }
    3.0 - slope(&x, &y) / 2.0
}

#[test]
fn weierstrass_mandelbrot_recovers_its_fractal_dimension() {
    let (n, dx) = (512usize, 0.2e-6);
    for &d in &[2.2, 2.4, 2.6] {
        let s = TextureSpec::FractalWm {
            rq: 1e-6,
            fractal_dimension: d,
            gamma: None,
            ridges: None,
            wavelength: None,
        }
        .generate(n, n, dx, dx, 3)
        .unwrap();
        let dm = structure_function_dimension(&s, 4, 40);
        eprintln!("WM D = {d}: measured {dm:.4}");
        assert!((dm - d).abs() < 0.1, "D = {d}: measured {dm}");
    }
}

/// Fraction of grid points below the plateau.
fn pit_fraction(s: &Surface) -> f64 {
    s.heights.iter().filter(|&&h| h < 0.0).count() as f64 / s.heights.len() as f64
}

#[test]
fn dimple_area_density_and_depth_are_honoured() {
    let depth = 3e-6;
    // Elliptic and circular dimples on both lattices; the map spans whole lattice periods so
    // the measured fraction is not biased by cut cells at the border.
    let cases: Vec<(TextureSpec, f64, f64, Layout)> = vec![
        (20e-6, 20e-6, 0.0, 0.3, Layout::Square),
        (20e-6, 20e-6, 0.0, 0.5, Layout::Hexagonal),
        (30e-6, 15e-6, 35.0, 0.2, Layout::Square),
        (30e-6, 15e-6, -60.0, 0.25, Layout::Hexagonal),
    ]
    .into_iter()
    .map(|(major, minor, angle, density, layout)| {
        let spec = if major == minor {
            TextureSpec::Dimples {
                diameter: major,
                depth,
                density,
                layout,
                profile: DimpleProfile::Flat,
                rq: None,
            }
        } else {
            TextureSpec::EllipticDimples {
                major,
                minor,
                angle_deg: angle,
                depth,
                density,
                layout,
                profile: DimpleProfile::Flat,
                rq: None,
            }
        };
        (spec, PI * major * minor / 4.0, density, layout)
    })
    .collect();
    for (spec, area, density, layout) in cases {
        // Independent lattice geometry: square cell a^2 per dimple, hexagonal sqrt(3)/2 a^2.
        let (a, period_y) = match layout {
            Layout::Square => ((area / density).sqrt(), 1.0),
            Layout::Hexagonal => {
                let a = (area / density / (3f64.sqrt() / 2.0)).sqrt();
                (a, 3f64.sqrt())
            }
        };
        let (nx, ny) = (640usize, 640usize);
        // 12 lattice periods along x; along y 12 (square) or 7 (hexagonal, period sqrt(3) a).
        let (cx, cy) = (12.0, if period_y > 1.0 { 7.0 } else { 12.0 });
        let dx = cx * a / nx as f64;
        let dy = cy * period_y * a / ny as f64;
        let s = spec.generate(nx, ny, dx, dy, 0).unwrap();
        let f = pit_fraction(&s);
        let st = areal_stats(&s);
        eprintln!(
            "{} {layout:?}: density {f:.4} vs {density} (rel {:.4})",
            spec.name(),
            rel(f, density)
        );
        assert!(
            rel(f, density) < 0.02,
            "{} {layout:?}: density {f} vs {density}",
            spec.name()
        );
        let max = s.heights.iter().cloned().fold(f64::MIN, f64::max);
        let min = s.heights.iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!(max, 0.0, "plateau");
        assert_eq!(min, -depth, "flat bottom at the full depth");
        assert!(rel(st.sz, depth) < 1e-12);
    }
}

#[test]
fn dimple_bottom_shapes_reach_the_depth_at_the_centre() {
    let (d, depth) = (20e-6, 2e-6);
    for profile in [DimpleProfile::Spherical, DimpleProfile::Conical] {
        let spec = TextureSpec::Dimples {
            diameter: d,
            depth,
            density: 0.3,
            layout: Layout::Square,
            profile,
            rq: None,
        };
        // Profile along y = 0 through the centres, fine grid.
        let s = spec.generate(4000, 1, 0.05e-6, 0.05e-6, 0).unwrap();
        let min = s.heights.iter().cloned().fold(f64::MAX, f64::min);
        assert!(
            min >= -depth && min < -0.99 * depth,
            "{profile:?}: deepest {min}"
        );
        // Mean depth of the pit over its chord through the centre: sphere cap and cone.
        let a = (PI * d * d / 4.0 / 0.3).sqrt();
        let i0 = (0.5 * a / 0.05e-6).round() as usize;
        let half = (0.5 * d / 0.05e-6) as usize;
        let chord: Vec<f64> = s.heights[i0 - half + 1..i0 + half].to_vec();
        let mean = -chord.iter().sum::<f64>() / chord.len() as f64;
        let r = d / 2.0;
        let want = match profile {
            DimpleProfile::Conical => depth / 2.0,
            _ => {
                // (1/2r) int_{-r}^{r} (sqrt(R^2 - x^2) - (R - h)) dx
                let big = (r * r + depth * depth) / (2.0 * depth);
                let integral = r * (big * big - r * r).sqrt() + big * big * (r / big).asin();
                integral / (2.0 * r) - (big - depth)
            }
        };
        assert!(
            rel(mean, want) < 0.01,
            "{profile:?}: mean chord depth {mean} vs {want}"
        );
    }
}

#[test]
fn grooves_chevrons_and_carpet_cover_their_area_fractions() {
    let (w, p) = (6e-6, 24e-6);
    // Grooves across x: the map spans 16 pitches.
    let g = TextureSpec::Grooves {
        width: w,
        depth: 1e-6,
        pitch: p,
        angle_deg: 0.0,
        rq: None,
    }
    .generate(960, 8, 16.0 * p / 960.0, 1e-6, 0)
    .unwrap();
    assert!(
        rel(pit_fraction(&g), w / p) < 0.02,
        "grooves {}",
        pit_fraction(&g)
    );
    // Chevrons: each arm is w / cos(angle) wide along x.
    let alpha: f64 = 30.0;
    let c = TextureSpec::Chevrons {
        width: w,
        depth: 1e-6,
        pitch: p,
        angle_deg: alpha,
        rq: None,
    }
    .generate(960, 400, 16.0 * p / 960.0, 0.25e-6, 0)
    .unwrap();
    let want = w / alpha.to_radians().cos() / p;
    assert!(
        rel(pit_fraction(&c), want) < 0.02,
        "chevrons {} vs {want}",
        pit_fraction(&c)
    );
    // Sierpinski carpet: exactly 1 - (8/9)^level of the cells.
    for level in 1..=4u32 {
        let n = 3usize.pow(level) * 3;
        let s = TextureSpec::Sierpinski {
            level,
            depth: 1e-6,
            rq: None,
        }
        .generate(n, n, 1e-6, 1e-6, 0)
        .unwrap();
        let want = 1.0 - (8.0f64 / 9.0).powi(level as i32);
        assert!(
            rel(pit_fraction(&s), want) < 1e-12,
            "level {level}: {}",
            pit_fraction(&s)
        );
        let min = s.heights.iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!(min, -1e-6);
    }
}

#[test]
fn semi_ellipse_is_contiguous_half_ellipses() {
    // z = b sqrt(1 - (2 xi / L)^2): mean b pi / 4, mean square 2 b^2 / 3, so
    // Rq = b sqrt(2/3 - pi^2/16) and the crest sits b (1 - pi/4) above the mean.
    let (rq, l) = (1e-6, 20e-6);
    let s = TextureSpec::SemiEllipse { rq, wavelength: l }
        .generate(4096 * 4, 1, l / 4096.0, 1.0, 0)
        .unwrap();
    let b = rq / (2.0 / 3.0 - PI * PI / 16.0).sqrt();
    let st = areal_stats(&s);
    assert!(
        rel(st.sp, b * (1.0 - PI / 4.0)) < 1e-3,
        "Sp {} vs {}",
        st.sp,
        b * (1.0 - PI / 4.0)
    );
    assert!(
        rel(st.sv, b * PI / 4.0) < 1e-3,
        "Sv {} vs {}",
        st.sv,
        b * PI / 4.0
    );
}

#[test]
fn invalid_parameters_name_their_field() {
    let g = |spec: TextureSpec| field_of(spec.generate(64, 64, 1e-6, 1e-6, 0).unwrap_err());
    assert_eq!(
        g(TextureSpec::Sine {
            rq: 1e-6,
            wavelength: -20e-6
        }),
        "wavelength"
    );
    assert_eq!(
        g(TextureSpec::Random {
            rq: 1e-6,
            wavelength: 1.5e-6
        }),
        "wavelength"
    );
    assert_eq!(
        g(TextureSpec::SemiEllipse {
            rq: 0.0,
            wavelength: 20e-6
        }),
        "rq"
    );
    assert_eq!(
        g(TextureSpec::Sine {
            rq: f64::NAN,
            wavelength: 20e-6
        }),
        "rq"
    );
    let dimples = |density: f64, layout: Layout| TextureSpec::Dimples {
        diameter: 10e-6,
        depth: 1e-6,
        density,
        layout,
        profile: DimpleProfile::Flat,
        rq: None,
    };
    assert_eq!(g(dimples(0.95, Layout::Hexagonal)), "density");
    assert_eq!(g(dimples(0.0, Layout::Square)), "density");
    // Square lattice: touching circles at pi/4 = 0.785.
    assert_eq!(g(dimples(0.8, Layout::Square)), "density");
    assert!(
        dimples(0.8, Layout::Hexagonal)
            .generate(64, 64, 1e-6, 1e-6, 0)
            .is_ok()
    );
    assert_eq!(
        g(TextureSpec::Dimples {
            diameter: 1.5e-6,
            depth: 1e-6,
            density: 0.2,
            layout: Layout::Square,
            profile: DimpleProfile::Flat,
            rq: Some(0.0),
        }),
        "diameter"
    );
    assert_eq!(
        g(TextureSpec::Dimples {
            diameter: 10e-6,
            depth: 1e-6,
            density: 0.2,
            layout: Layout::Square,
            profile: DimpleProfile::Flat,
            rq: Some(0.0),
        }),
        "rq"
    );
    assert_eq!(
        g(TextureSpec::FractalWm {
            rq: 1e-6,
            fractal_dimension: 3.2,
            gamma: None,
            ridges: None,
            wavelength: None
        }),
        "fractal_dimension"
    );
    assert_eq!(
        g(TextureSpec::SelfAffine {
            rq: 1e-6,
            hurst: 1.5,
            rolloff_wavelength: None,
            long_cutoff: None,
            short_cutoff: None
        }),
        "hurst"
    );
    assert_eq!(
        g(TextureSpec::Sierpinski {
            level: 7,
            depth: 1e-6,
            rq: None
        }),
        "level"
    );
    assert_eq!(
        g(TextureSpec::Sierpinski {
            level: 4,
            depth: 1e-6,
            rq: None
        }),
        "level"
    );
    assert_eq!(
        g(TextureSpec::Grooves {
            width: 10e-6,
            depth: 1e-6,
            pitch: 8e-6,
            angle_deg: 0.0,
            rq: None
        }),
        "pitch"
    );
    let e = TextureSpec::Sine {
        rq: 1e-6,
        wavelength: 1e-6,
    }
    .generate(64, 1, 1e-6, 1e-6, 0)
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("wavelength") && msg.contains(">= 2 grid steps"),
        "{msg}"
    );
    assert!(e.is_user_input());
    assert_eq!(
        field_of(
            TextureSpec::Smooth
                .generate(0, 4, 1e-6, 1e-6, 0)
                .unwrap_err()
        ),
        "nx"
    );
    assert_eq!(
        field_of(
            TextureSpec::Smooth
                .generate(4, 4, -1e-6, 1e-6, 0)
                .unwrap_err()
        ),
        "dx"
    );
}

#[test]
fn names_match_the_serde_tags() {
    for spec in all_with_rq().into_iter().chain([TextureSpec::Smooth]) {
        let v = serde_json::to_value(&spec).unwrap();
        assert_eq!(v["pattern"], spec.name());
    }
}

/// The deterministic patterns are fixed functions of the coordinates `generate_at` is given:
/// a map from another origin on half the spacing equals the first one at every point the two
/// share (dimples and grooves, to rounding, 1e-12 of the depth: no Rq scaling), and a sine
/// from the origin L/4 starts at
/// its crest. Anchored at each map's first point (before), the second map was shifted by its
/// origin.
#[test]
fn deterministic_patterns_follow_the_origin() {
    use cimt::texture::{DimpleProfile, Layout, TextureSpec};
    let (dx, n) = (1e-6, 64usize);
    let specs = [
        TextureSpec::Dimples {
            diameter: 20e-6,
            depth: 1e-6,
            density: 0.2,
            layout: Layout::Hexagonal,
            profile: DimpleProfile::Spherical,
            rq: None,
        },
        TextureSpec::Grooves {
            width: 8e-6,
            depth: 1e-6,
            pitch: 30e-6,
            angle_deg: 20.0,
            rq: None,
        },
    ];
    for spec in specs {
        let a = spec.generate_at(n, n, dx, dx, 1, [0.0, 0.0]).unwrap();
        let shift = [7.0 * dx, 5.0 * dx];
        let b = spec
            .generate_at(2 * n, 2 * n, 0.5 * dx, 0.5 * dx, 1, shift)
            .unwrap();
        let mut shared = 0;
        for j in 0..2 * n {
            for i in 0..2 * n {
                let (ia, ja) = (i / 2 + 7, j / 2 + 5);
                if i % 2 == 0 && j % 2 == 0 && ia < n && ja < n {
                    let (hb, ha) = (b.heights[j * 2 * n + i], a.heights[ja * n + ia]);
                    assert!(
                        (hb - ha).abs() <= 1e-12 * 1e-6,
                        "{} at ({i}, {j}): {hb:e} vs {ha:e}",
                        spec.name()
                    );
                    shared += 1;
                }
            }
        }
        assert!(shared > 1000, "{}: {shared} shared points", spec.name());
        assert!(a.heights.iter().any(|&h| h < -0.5e-6), "{}", spec.name());
    }
    let (rq, l) = (1e-6, 32e-6);
    let sine = TextureSpec::Sine { rq, wavelength: l };
    let s = sine
        .generate_at(128, 1, l / 32.0, l / 32.0, 1, [0.25 * l, 0.0])
        .unwrap();
    let crest = 2f64.sqrt() * rq;
    assert!((s.heights[0] - crest).abs() < 1e-12, "{:e}", s.heights[0]);
    assert!((s.heights[16] + crest).abs() < 1e-12, "{:e}", s.heights[16]);
}

/// `continue_map` continues a generated map beyond its edges: a `fractal-wm` profile and map
/// and a sine from an origin of whole spacings off, on both sides of the frame, equal the
/// frame's own map at every point the two share (to rounding, 1e-9 Rq: the series' phases
/// are large), and keep the frame's RMS scaling where they do not (the continued profile's
/// RMS over a window as long as the frame is within 35 % of Rq). Drawn with `generate_at`
/// instead, a map as long as the window took its own longest wavelength and scaling: another
/// surface. The patterns that are not functions of the coordinates are refused.
#[test]
fn continued_maps_are_the_frame_map_beyond_its_edges() {
    use cimt::texture::MapGrid;
    let rq = 1e-6;
    let wm = TextureSpec::FractalWm {
        rq,
        fractal_dimension: 2.4,
        gamma: None,
        ridges: None,
        wavelength: None,
    };
    let sine = TextureSpec::Sine {
        rq,
        wavelength: 40e-6,
    };
    let dx = 1e-6;
    for (spec, ny) in [(&wm, 1usize), (&wm, 24), (&sine, 1)] {
        let frame = MapGrid {
            nx: 400,
            ny,
            dx,
            dy: dx,
        };
        let map = spec.generate(frame.nx, ny, dx, dx, 5).unwrap();
        for shift in [-150i64, 90] {
            let oy = if ny > 1 { 3 } else { 0 };
            let c = spec
                .continue_map(frame, 5, 400, ny, [shift as f64 * dx, oy as f64 * dx])
                .unwrap();
            let mut shared = 0;
            for j in 0..ny.saturating_sub(oy as usize) {
                for i in 0..400i64 {
                    let k = i + shift;
                    if (0..400).contains(&k) {
                        let (a, b) = (
                            c.heights[j * 400 + i as usize],
                            map.heights[(j + oy as usize) * 400 + k as usize],
                        );
                        assert!(
                            (a - b).abs() < 1e-9 * rq,
                            "{} {ny} {shift}: {a:e} vs {b:e}",
                            spec.name()
                        );
                        shared += 1;
                    }
                }
            }
            assert!(shared >= 250 * ny.saturating_sub(oy as usize), "{shared}");
            let mean = c.heights.iter().sum::<f64>() / c.heights.len() as f64;
            let rms = (c.heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>()
                / c.heights.len() as f64)
                .sqrt();
            assert!(
                rel(rms, rq) < 0.35,
                "{} {ny} {shift}: rms {rms:e}",
                spec.name()
            );
        }
    }
    // The same window drawn on its own is another surface.
    let frame = MapGrid {
        nx: 400,
        ny: 1,
        dx,
        dy: dx,
    };
    let own = wm.generate_at(400, 1, dx, dx, 5, [90.0 * dx, 0.0]).unwrap();
    let cont = wm.continue_map(frame, 5, 400, 1, [90.0 * dx, 0.0]).unwrap();
    let diff = own
        .heights
        .iter()
        .zip(&cont.heights)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff > 0.1 * rq, "{diff:e}");
    for spec in [
        TextureSpec::Random {
            rq,
            wavelength: 30e-6,
        },
        TextureSpec::SelfAffine {
            rq,
            hurst: 0.8,
            rolloff_wavelength: None,
            long_cutoff: None,
            short_cutoff: None,
        },
    ] {
        let err = spec.continue_map(frame, 5, 100, 1, [0.0; 2]).unwrap_err();
        assert!(
            matches!(&err, CimtError::InvalidParameter { field, .. } if field == "texture.pattern"),
            "{err}"
        );
    }
    let err = wm.continue_map(frame, 5, 100, 4, [0.0; 2]).unwrap_err();
    assert!(err.to_string().contains("ny"), "{err}");
}
