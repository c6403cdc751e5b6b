//! Plot helpers: sizes, text rendering with the embedded font, atomic output.

use cimt::io::plot::{self, LinePlot};
use cimt::texture::Surface;

fn decode_rgb(png_bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0u8; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    (info.width, info.height, buf)
}

/// Number of dark pixels (all channels < 100) in the rectangle `[x0, x1) x [y0, y1)`.
fn dark_pixels(rgb: &[u8], w: u32, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let k = 3 * (y * w + x) as usize;
            if rgb[k] < 100 && rgb[k + 1] < 100 && rgb[k + 2] < 100 {
                n += 1;
            }
        }
    }
    n
}

fn plot_with_title(title: &str) -> LinePlot {
    let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
    let y1: Vec<f64> = x.iter().map(|v| v.sin()).collect();
    let y2: Vec<f64> = x.iter().map(|v| 0.5 * v.cos()).collect();
    LinePlot::new(title, "time, s", "force, N", x)
        .with_series("sin", y1)
        .with_series("cos", y2)
}

#[test]
fn line_plot_png_draws_the_title_text() {
    let with = plot::render_line_plot_png(&plot_with_title("Mesh force")).unwrap();
    let without = plot::render_line_plot_png(&plot_with_title("")).unwrap();
    let (w, h, a) = decode_rgb(&with);
    assert_eq!((w, h), (1024, 640));
    let (_, _, b) = decode_rgb(&without);
    // The caption band (top 40 px, middle of the width) holds glyph pixels only with a title:
    // this fails if the embedded font did not register and no text is drawn.
    let band = ((w / 2 - 150, w / 2 + 150), (0, 40));
    let n_with = dark_pixels(&a, w, band.0, band.1);
    let n_without = dark_pixels(&b, w, band.0, band.1);
    assert!(n_with > 100, "title glyph pixels: {n_with}");
    assert_eq!(n_without, 0);
}

#[test]
fn line_plot_svg_holds_title_labels_and_legend() {
    let svg = plot::render_line_plot_svg(&plot_with_title("Mesh force")).unwrap();
    for t in ["<svg", "Mesh force", "time, s", "force, N", "sin", "cos"] {
        assert!(svg.contains(t), "svg lacks {t}");
    }
}

#[test]
fn line_plot_rejects_series_of_the_wrong_length() {
    let p = LinePlot::new("t", "x", "y", vec![0.0, 1.0, 2.0]).with_series("bad", vec![1.0]);
    assert!(plot::render_line_plot_png(&p).is_err());
    assert!(plot::render_line_plot_svg(&p).is_err());
    assert!(plot::render_line_plot_png(&LinePlot::new("t", "x", "y", vec![])).is_err());
}

#[test]
fn heatmap_and_plot_files_are_written_atomically_and_deterministically() {
    let d = tempfile::tempdir().unwrap();
    let (nx, ny) = (40, 20);
    let h: Vec<f64> = (0..nx * ny)
        .map(|k| 1e-6 * ((k % nx) as f64 * 0.3).sin() * ((k / nx) as f64 * 0.2).cos())
        .collect();
    let s = Surface::new(nx, ny, 1e-6, 2e-6, h).unwrap();
    let a = d.path().join("a.png");
    let b = d.path().join("b.png");
    plot::heatmap_png(&a, &s, "heights").unwrap();
    plot::heatmap_png(&b, &s, "heights").unwrap();
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(bytes, std::fs::read(&b).unwrap());
    let (w, hgt, rgb) = decode_rgb(&bytes);
    assert_eq!((w, hgt), (900, 720));
    // The map area is coloured (viridis has no white): sample its centre.
    let k = 3 * ((hgt / 2) * w + w / 3) as usize;
    assert_ne!(&rgb[k..k + 3], &[255, 255, 255]);
    plot::line_plot_svg(&d.path().join("p.svg"), &plot_with_title("x")).unwrap();
    let mut names: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["a.png", "b.png", "p.svg"]);
    let e = plot::heatmap_png(&d.path().join("missing/h.png"), &s, "t").unwrap_err();
    assert!(e.to_string().contains("missing"), "{e}");
}
