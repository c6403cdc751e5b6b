//! ISO 25178-2 areal statistics against closed forms.

use std::f64::consts::{PI, SQRT_2, TAU};

use cimt::texture::{Surface, TextureSpec, areal_stats};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Sdr of `z = A sin(k x)` by a fine midpoint rule over one period (independent of the grid
/// scheme): `(1/L) int_0^L (sqrt(1 + (A k cos k x)^2) - 1) dx`.
fn sine_sdr(amp_slope: f64) -> f64 {
    let n = 200_000;
    (0..n)
        .map(|i| {
            let c = (TAU * (i as f64 + 0.5) / n as f64).cos();
            (1.0 + (amp_slope * c).powi(2)).sqrt() - 1.0
        })
        .sum::<f64>()
        / n as f64
}

#[test]
fn sine_with_64_points_per_period_has_closed_form_statistics() {
    let (rq, l) = (1.0e-6, 20.0e-6);
    let dx = l / 64.0;
    for &(nx, ny) in &[(64 * 8, 1usize), (64 * 4, 5usize)] {
        let s = TextureSpec::Sine { rq, wavelength: l }
            .generate(nx, ny, dx, dx, 1)
            .unwrap();
        let st = areal_stats(&s);
        let sdq = TAU * rq / l;
        let amp = SQRT_2 * rq;
        eprintln!(
            "sine {nx}x{ny}: ssk {:e}, sku-1.5 {:e}, sdq rel {:e}, sdr rel {:e}",
            st.ssk,
            st.sku - 1.5,
            rel(st.sdq, sdq),
            rel(st.sdr, sine_sdr(amp * TAU / l))
        );
        assert!(rel(st.sq, rq) < 1e-12, "Sq {}", st.sq);
        assert!(st.ssk.abs() < 1e-6, "Ssk {}", st.ssk);
        assert!(rel(st.sku, 1.5) < 1e-6, "Sku {}", st.sku);
        assert!(rel(st.sdq, sdq) < 1e-6, "Sdq {} vs {sdq}", st.sdq);
        // Mean of |A sin| over the 64 samples of a period: sum_{i<32} sin(pi i / 32) =
        // cot(pi / 64), so Sa = A cot(pi/64) / 32 (-> 2 A / pi for fine sampling). The samples
        // hit the crests and troughs exactly.
        let sa = amp / (PI / 64.0).tan() / 32.0;
        assert!(rel(st.sa, sa) < 1e-12, "Sa {} vs {sa}", st.sa);
        assert!(rel(sa, 2.0 * amp / PI) < 1e-3);
        assert!(
            rel(st.sp, amp) < 1e-12 && rel(st.sv, amp) < 1e-12,
            "Sp {} Sv {}",
            st.sp,
            st.sv
        );
        assert!(rel(st.sz, 2.0 * amp) < 1e-12);
        assert!(
            rel(st.sdr, sine_sdr(amp * TAU / l)) < 1e-6,
            "Sdr {}",
            st.sdr
        );
    }
}

#[test]
fn sine_along_y_uses_the_y_gradient() {
    let (amp, l, ny, nx) = (0.3e-6, 16.0e-6, 64 * 4, 3usize);
    let dy = l / 64.0;
    let mut h = vec![0.0; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            h[j * nx + i] = amp * (TAU * j as f64 * dy / l).sin();
        }
    }
    let s = Surface::new(nx, ny, 1e-3, dy, h).unwrap();
    let st = areal_stats(&s);
    let sdq = amp * TAU / l / SQRT_2;
    assert!(rel(st.sdq, sdq) < 1e-6, "Sdq {} vs {sdq}", st.sdq);
}

#[test]
fn plane_has_exact_gradient_statistics() {
    let (a, b) = (0.03, -0.04);
    let (nx, ny, dx, dy) = (40usize, 30usize, 1e-6, 2e-6);
    let mut h = vec![0.0; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            h[j * nx + i] = a * i as f64 * dx + b * j as f64 * dy;
        }
    }
    let st = areal_stats(&Surface::new(nx, ny, dx, dy, h).unwrap());
    assert!(rel(st.sdq, 0.05) < 1e-10, "Sdq {}", st.sdq);
    let sdr = (1.0f64 + 0.05 * 0.05).sqrt() - 1.0;
    assert!(rel(st.sdr, sdr) < 1e-9, "Sdr {} vs {sdr}", st.sdr);
}

#[test]
fn single_spike_has_bernoulli_moments() {
    // One point at height c among N: Bernoulli(p = 1/N) scaled by c.
    let (nx, ny, c) = (25usize, 20usize, 2.0e-6);
    let n = (nx * ny) as f64;
    let mut h = vec![0.0; nx * ny];
    h[7 * nx + 11] = c;
    let st = areal_stats(&Surface::new(nx, ny, 1e-6, 1e-6, h).unwrap());
    let p = 1.0 / n;
    let q = 1.0 - p;
    assert!(rel(st.sq, c * (p * q).sqrt()) < 1e-12);
    assert!(rel(st.sa, c * 2.0 * p * q) < 1e-12);
    assert!(
        rel(st.ssk, (q - p) / (p * q).sqrt()) < 1e-12,
        "Ssk {}",
        st.ssk
    );
    assert!(
        rel(st.sku, (1.0 - 3.0 * p * q) / (p * q)) < 1e-12,
        "Sku {}",
        st.sku
    );
    assert!(rel(st.sp, c * q) < 1e-12 && rel(st.sv, c * p) < 1e-12);
    assert!(rel(st.sz, c) < 1e-12);
}

#[test]
fn flat_surface_has_zero_statistics() {
    let st = areal_stats(&Surface::flat(8, 8, 1e-6, 1e-6).unwrap());
    for v in [
        st.sq, st.sa, st.ssk, st.sku, st.sp, st.sv, st.sz, st.sdq, st.sdr,
    ] {
        assert_eq!(v, 0.0);
    }
}

#[test]
fn stats_serialize_with_iso_names() {
    let st = areal_stats(&Surface::flat(4, 1, 1e-6, 1e-6).unwrap());
    let v = serde_json::to_value(st).unwrap();
    for k in ["sq", "sa", "ssk", "sku", "sp", "sv", "sz", "sdq", "sdr"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
}
