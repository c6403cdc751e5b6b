//! Round trips of every texture-map export, determinism, atomicity and robustness of readers.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use cimt::CimtError;
use cimt::io::{
    self, HeightGrid, MapFormat, Sidecar, csv_grid, npy, png16, read_sidecar, read_surface,
    sidecar_path, write_atomic, write_json_atomic, write_sidecar, write_surface, x3p,
};
use cimt::texture::Surface;
use md5::{Digest, Md5};

/// A sum of sines on a non-square grid, with awkward values (1/3, 0.1 + 0.2, -0.0, tiny and
/// large magnitudes) that only an exact float format reproduces bit for bit.
fn sines(nx: usize, ny: usize) -> Surface {
    let dx = 0.1e-6 / 3.0; // not a short decimal
    let dy = 0.7e-6;
    let mut h = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let x = i as f64 * dx;
            let y = j as f64 * dy;
            h.push(
                1.0e-6 * (2.0 * std::f64::consts::PI * x / 20e-6).sin()
                    + 0.3e-6 * (2.0 * std::f64::consts::PI * y / 7e-6).cos()
                    + 1e-9 * ((i * 7 + j * 3) as f64).sin(),
            );
        }
    }
    h[0] = -0.0;
    h[1] = (0.1 + 0.2) * 1e-6;
    h[2] = 1.0e-6 / 3.0;
    h[3] = 5e-324; // smallest subnormal
    h[4] = -2.5e-6;
    Surface::new(nx, ny, dx, dy, h).unwrap()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn assert_exact(a: &Surface, b: &Surface) {
    assert_eq!((a.nx, a.ny), (b.nx, b.ny), "shape");
    assert_eq!(a.dx.to_bits(), b.dx.to_bits(), "dx {} vs {}", a.dx, b.dx);
    assert_eq!(a.dy.to_bits(), b.dy.to_bits(), "dy {} vs {}", a.dy, b.dy);
    assert_eq!(
        bits(&a.heights),
        bits(&b.heights),
        "heights differ in some bit"
    );
}

/// Files in `dir` (names), sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn npy_round_trip_is_bit_exact_with_sidecar_spacing() {
    let d = tmp();
    let p = d.path().join("map.npy");
    let s = sines(37, 11);
    write_surface(&p, &s).unwrap();
    // Without sidecar or hint the spacing is unknown and the message names --dx.
    let err = read_surface(&p, None).unwrap_err();
    assert!(matches!(err, CimtError::InvalidParameter { .. }), "{err}");
    assert!(err.to_string().contains("--dx"), "{err}");
    // With a hint: heights exact, dx = dy = hint.
    let r = read_surface(&p, Some(2e-6)).unwrap();
    assert_eq!(bits(&r.heights), bits(&s.heights));
    assert_eq!((r.dx, r.dy), (2e-6, 2e-6));
    // With the sidecar: everything exact, and the sidecar wins over the hint.
    write_sidecar(&p, &Sidecar::for_surface(&s, "npy")).unwrap();
    assert_exact(&read_surface(&p, Some(2e-6)).unwrap(), &s);
    assert_exact(&read_surface(&p, None).unwrap(), &s);
}

#[test]
fn npy_header_is_numpy_float64_c_order() {
    let d = tmp();
    let p = d.path().join("m.npy");
    let s = sines(5, 3);
    npy::write_npy(&p, &s).unwrap();
    let b = fs::read(&p).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = std::str::from_utf8(&b[10..10 + hl]).unwrap();
    assert!(header.contains("'descr': '<f8'"), "{header}");
    assert!(header.contains("'fortran_order': False"), "{header}");
    assert!(header.contains("'shape': (3, 5)"), "{header}");
    assert_eq!((10 + hl) % 16, 0, "data aligned");
    // The data block is exactly the row-major heights as little-endian f64.
    let data: Vec<u8> = s.heights.iter().flat_map(|h| h.to_le_bytes()).collect();
    assert_eq!(&b[10 + hl..], &data[..]);
}

#[test]
fn npy_one_dimensional_is_a_profile() {
    let d = tmp();
    let p = d.path().join("p.npy");
    // Hand-built NPY 1.0 file of shape (4,).
    let mut header = "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }".to_string();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(header.len() as u16).to_le_bytes());
    b.extend_from_slice(header.as_bytes());
    for v in [1.0f64, -2.0, 3.5, 0.25] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    fs::write(&p, &b).unwrap();
    let g = npy::read_npy(&p).unwrap();
    assert_eq!(
        g,
        HeightGrid {
            nx: 4,
            ny: 1,
            heights: vec![1.0, -2.0, 3.5, 0.25],
            spacing: None
        }
    );
}

/// A hand-built NPY 1.0 file with the given header dict and f64 data.
fn npy_bytes(dict: &str, data: &[f64]) -> Vec<u8> {
    let mut header = dict.to_string();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(header.len() as u16).to_le_bytes());
    b.extend_from_slice(header.as_bytes());
    for v in data {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b
}

#[test]
fn npy_fortran_order_is_read_in_logical_order() {
    let d = tmp();
    let p = d.path().join("f.npy");
    // The (2, 3) array [[1, 2, 3], [4, 5, 6]] stored column-major.
    let dict = "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }";
    fs::write(&p, npy_bytes(dict, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0])).unwrap();
    let g = npy::read_npy(&p).unwrap();
    assert_eq!((g.nx, g.ny), (3, 2));
    assert_eq!(g.heights, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn csv_round_trip_is_bit_exact_and_carries_spacing() {
    let d = tmp();
    let p = d.path().join("map.csv");
    let s = sines(23, 9);
    write_surface(&p, &s).unwrap();
    assert_exact(&read_surface(&p, None).unwrap(), &s);
    let text = fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 9, "header + ny rows");
    assert!(lines[0].starts_with('#'));
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 23));
    // Without the header line the spacing must come from the hint.
    let q = d.path().join("bare.csv");
    csv_grid::write_csv_with(&q, &s, false).unwrap();
    assert!(!fs::read_to_string(&q).unwrap().contains('#'));
    let r = read_surface(&q, Some(1e-6)).unwrap();
    assert_eq!(bits(&r.heights), bits(&s.heights));
    assert_eq!(r.dx, 1e-6);
}

#[test]
fn csv_rejects_ragged_rows_and_bad_numbers_naming_the_line() {
    let d = tmp();
    let p = d.path().join("bad.csv");
    fs::write(&p, "1,2,3\n4,5\n").unwrap();
    let e = csv_grid::read_csv(&p).unwrap_err();
    assert!(
        matches!(e, CimtError::Format { .. }) && e.to_string().contains("line 2"),
        "{e}"
    );
    fs::write(&p, "1,2\n3,abc\n").unwrap();
    let e = csv_grid::read_csv(&p).unwrap_err();
    assert!(
        e.to_string().contains("line 2") && e.to_string().contains("abc"),
        "{e}"
    );
    fs::write(&p, "1,NaN\n").unwrap();
    assert!(matches!(
        csv_grid::read_csv(&p),
        Err(CimtError::Format { .. })
    ));
    fs::write(
        &p,
        "# cimt height map: nx=3 ny=1 dx_m=1e-6 dy_m=1e-6\n1,2\n",
    )
    .unwrap();
    let e = csv_grid::read_csv(&p).unwrap_err();
    assert!(e.to_string().contains("3 x 1"), "{e}");
}

#[test]
fn png_round_trip_within_half_a_quantization_step() {
    let d = tmp();
    let p = d.path().join("map.png");
    let s = sines(64, 17);
    write_surface(&p, &s).unwrap();
    let r = read_surface(&p, None).unwrap();
    assert_eq!((r.nx, r.ny), (s.nx, s.ny));
    assert_eq!(r.dx.to_bits(), s.dx.to_bits());
    assert_eq!(r.dy.to_bits(), s.dy.to_bits());
    let (lo, hi) = s
        .heights
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &h| (a.min(h), b.max(h)));
    let step = png16::quantization_step(lo, hi);
    let max_err = s
        .heights
        .iter()
        .zip(&r.heights)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "png: step {step:e} m, max error {max_err:e} m ({:.3} steps)",
        max_err / step
    );
    assert!(
        max_err <= 0.5 * step * (1.0 + 1e-9),
        "max error {max_err:e} > step/2 {:e}",
        step / 2.0
    );
    // The extreme values map to grey levels 0 and 65535 and come back (nearly) exactly.
    let rmin = r.heights.iter().cloned().fold(f64::MAX, f64::min);
    let rmax = r.heights.iter().cloned().fold(f64::MIN, f64::max);
    assert!((rmin - lo).abs() <= 1e-15 * lo.abs() && (rmax - hi).abs() <= 1e-15 * hi.abs());
}

#[test]
fn png_of_a_flat_surface_reads_back_flat() {
    let d = tmp();
    let p = d.path().join("flat.png");
    let mut s = Surface::flat(8, 4, 1e-6, 2e-6).unwrap();
    s.heights.iter_mut().for_each(|h| *h = 3.0e-7);
    write_surface(&p, &s).unwrap();
    let r = read_surface(&p, None).unwrap();
    assert!(r.heights.iter().all(|&h| h == 3.0e-7));
}

#[test]
fn png_without_scale_chunks_is_a_format_error() {
    let d = tmp();
    let p = d.path().join("plain.png");
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 2, 2);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Sixteen);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(&[0u8; 8]).unwrap();
        w.finish().unwrap();
    }
    fs::write(&p, &out).unwrap();
    let e = read_surface(&p, Some(1e-6)).unwrap_err();
    assert!(
        matches!(e, CimtError::Format { .. }) && e.to_string().contains("cimt:z_min_m"),
        "{e}"
    );
}

fn unzip(path: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut z = zip::ZipArchive::new(fs::File::open(path).unwrap()).unwrap();
    let mut out = std::collections::BTreeMap::new();
    for k in 0..z.len() {
        let mut f = z.by_index(k).unwrap();
        let mut b = Vec::new();
        f.read_to_end(&mut b).unwrap();
        out.insert(f.name().unwrap().to_string(), b);
    }
    out
}

fn md5_hex(b: &[u8]) -> String {
    Md5::digest(b).iter().map(|x| format!("{x:02x}")).collect()
}

#[test]
fn x3p_round_trip_is_bit_exact_and_has_the_iso5436_layout() {
    let d = tmp();
    let p = d.path().join("map.x3p");
    let s = sines(31, 13);
    write_surface(&p, &s).unwrap();
    assert_exact(&read_surface(&p, None).unwrap(), &s);

    let members = unzip(&p);
    let names: Vec<&str> = members.keys().map(String::as_str).collect();
    assert_eq!(names, ["bindata/data.bin", "main.xml", "md5checksum.hex"]);
    let xml = std::str::from_utf8(&members["main.xml"]).unwrap();
    for needle in [
        r#"<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2""#,
        "<Revision>ISO5436 - 2000</Revision>",
        "<FeatureType>SUR</FeatureType>",
        "<SizeX>31</SizeX>",
        "<SizeY>13</SizeY>",
        "<SizeZ>1</SizeZ>",
        "<PointDataLink>bindata/data.bin</PointDataLink>",
        "<ChecksumFile>md5checksum.hex</ChecksumFile>",
        "</p:ISO5436_2>",
    ] {
        assert!(xml.contains(needle), "main.xml lacks {needle}");
    }
    // Independent checks: the data block is the heights, x fastest, little-endian f64 ...
    let data: Vec<u8> = s.heights.iter().flat_map(|h| h.to_le_bytes()).collect();
    assert_eq!(members["bindata/data.bin"], data);
    // ... its MD5 is declared in main.xml, and md5checksum.hex holds main.xml's MD5.
    assert!(xml.contains(&format!(
        "<MD5ChecksumPointData>{}</MD5ChecksumPointData>",
        md5_hex(&data)
    )));
    let sum = std::str::from_utf8(&members["md5checksum.hex"]).unwrap();
    assert_eq!(
        sum,
        format!("{} *main.xml\n", md5_hex(&members["main.xml"]))
    );
}

/// Rewrites one member of an x3p archive.
fn rezip(path: &Path, out: &Path, edit: impl Fn(&str, &mut Vec<u8>)) {
    let members = unzip(path);
    let mut w = zip::ZipWriter::new(fs::File::create(out).unwrap());
    for (name, mut body) in members {
        edit(&name, &mut body);
        w.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        w.write_all(&body).unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn x3p_checksums_are_verified() {
    let d = tmp();
    let p = d.path().join("map.x3p");
    write_surface(&p, &sines(8, 4)).unwrap();
    // One flipped bit in the data: the point-data MD5 no longer matches.
    let q = d.path().join("flip.x3p");
    rezip(&p, &q, |n, b| {
        if n == "bindata/data.bin" {
            b[17] ^= 1;
        }
    });
    let e = x3p::read_x3p(&q).unwrap_err();
    assert!(
        matches!(e, CimtError::Format { .. }) && e.to_string().contains("MD5"),
        "{e}"
    );
    // A changed comment in main.xml: md5checksum.hex no longer matches.
    let q = d.path().join("xml.x3p");
    rezip(&p, &q, |n, b| {
        if n == "main.xml" {
            *b = String::from_utf8(b.clone())
                .unwrap()
                .replace("Synthetic", "Edited")
                .into_bytes();
        }
    });
    let e = x3p::read_x3p(&q).unwrap_err();
    assert!(e.to_string().contains("main.xml MD5"), "{e}");
    // Data of the wrong length.
    let q = d.path().join("short.x3p");
    rezip(&p, &q, |n, b| {
        if n == "bindata/data.bin" {
            b.truncate(b.len() - 8);
        }
    });
    let e = x3p::read_x3p(&q).unwrap_err();
    assert!(matches!(e, CimtError::Format { .. }), "{e}");
}

#[test]
fn x3p_date_comes_from_the_metadata() {
    let d = tmp();
    let p = d.path().join("dated.x3p");
    let meta = x3p::X3pMeta {
        date: "2026-12-13T01:00:00Z".into(),
        ..Default::default()
    };
    x3p::write_x3p_with(&p, &sines(4, 3), &meta).unwrap();
    let xml = String::from_utf8(unzip(&p)["main.xml"].clone()).unwrap();
    assert!(xml.contains("<Date>2026-12-13T01:00:00Z</Date>"));
    assert!(xml.contains("<Type>Software</Type>"));
}

#[test]
fn sidecar_round_trip_and_naming() {
    let d = tmp();
    let p = d.path().join("best.x3p");
    let s = sines(6, 5);
    let mut sc = Sidecar::for_surface(&s, "x3p");
    sc.generator = "sine".into();
    sc.parameters = serde_json::json!({"wavelength": 20e-6, "rq": 1.0e-6});
    sc.statistics = serde_json::json!({"sq": 0.7071067811865476e-6, "ssk": -0.0});
    sc.seed = Some(u64::MAX);
    write_sidecar(&p, &sc).unwrap();
    assert_eq!(sidecar_path(&p), d.path().join("best.x3p.json"));
    let back = read_sidecar(&p).unwrap().unwrap();
    assert_eq!(back, sc);
    assert_eq!(
        back.dx.to_bits(),
        s.dx.to_bits(),
        "dx survives JSON exactly"
    );
    assert_eq!(back.crate_version, env!("CARGO_PKG_VERSION"));
    assert!(read_sidecar(&d.path().join("none.npy")).unwrap().is_none());
    // A sidecar of another map (wrong shape) is refused when reading the map.
    let q = d.path().join("m.npy");
    write_surface(&q, &s).unwrap();
    write_sidecar(&q, &Sidecar::for_surface(&sines(7, 5), "npy")).unwrap();
    let e = read_surface(&q, None).unwrap_err();
    assert!(
        matches!(e, CimtError::Format { .. }) && e.to_string().contains("7 x 5"),
        "{e}"
    );
    // write_surface_with_sidecar fills grid and format.
    let r = d.path().join("r.csv");
    io::write_surface_with_sidecar(&r, &s, &Sidecar::for_surface(&sines(3, 2), "?")).unwrap();
    let back = read_sidecar(&r).unwrap().unwrap();
    assert_eq!((back.nx, back.ny, back.format.as_str()), (6, 5, "csv"));
}

#[test]
fn same_surface_gives_byte_identical_files() {
    let d = tmp();
    let s = sines(19, 7);
    for ext in ["npy", "csv", "png", "x3p"] {
        let a = d.path().join(format!("a.{ext}"));
        let b = d.path().join(format!("b.{ext}"));
        write_surface(&a, &s).unwrap();
        write_surface(&b, &s).unwrap();
        assert_eq!(
            fs::read(&a).unwrap(),
            fs::read(&b).unwrap(),
            "{ext} not deterministic"
        );
        // Rewriting over an existing file gives the same bytes too.
        write_surface(&a, &s).unwrap();
        assert_eq!(
            fs::read(&a).unwrap(),
            fs::read(&b).unwrap(),
            "{ext} rewrite differs"
        );
        write_sidecar(&a, &Sidecar::for_surface(&s, ext)).unwrap();
        write_sidecar(&b, &Sidecar::for_surface(&s, ext)).unwrap();
        assert_eq!(
            fs::read(sidecar_path(&a)).unwrap(),
            fs::read(sidecar_path(&b)).unwrap()
        );
    }
}

#[test]
fn unwritable_path_gives_an_io_error_naming_the_path() {
    let d = tmp();
    let s = sines(4, 3);
    for ext in ["npy", "csv", "png", "x3p", "json"] {
        let p = d.path().join("no-such-dir").join(format!("map.{ext}"));
        let e = if ext == "json" {
            write_json_atomic(&p, &serde_json::json!({"a": 1})).unwrap_err()
        } else {
            write_surface(&p, &s).unwrap_err()
        };
        match &e {
            CimtError::Io { path, source } => {
                assert_eq!(path, &p.display().to_string());
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound, "{e}");
            }
            other => panic!("{ext}: expected Io error, got {other:?}"),
        }
        assert!(e.to_string().contains("no-such-dir"), "{e}");
    }
    assert!(listing(d.path()).is_empty());
}

/// A missing input file is reported with the path and its OS error once, both in the message
/// and in the error chain the command line prints (`error: {err:#}`).
#[test]
fn a_missing_input_file_names_its_os_error_once() {
    let d = tmp();
    for ext in ["npy", "csv", "png", "x3p"] {
        let p = d.path().join(format!("missing.{ext}"));
        let e = read_surface(&p, Some(1e-6)).unwrap_err();
        let os = match &e {
            CimtError::Io { path, source } => {
                assert_eq!(path, &p.display().to_string());
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound, "{e}");
                source.to_string()
            }
            other => panic!("{ext}: expected Io error, got {other:?}"),
        };
        let message = e.to_string();
        let chain = format!("{:#}", anyhow::Error::from(e));
        for text in [message, chain] {
            assert_eq!(text.matches(&os).count(), 1, "{ext}: {text}");
            assert!(text.contains(&format!("missing.{ext}")), "{ext}: {text}");
        }
    }
}

#[test]
fn unknown_extension_lists_the_accepted_ones() {
    let d = tmp();
    let s = sines(4, 3);
    for p in [d.path().join("map.tif"), d.path().join("map")] {
        let e = write_surface(&p, &s).unwrap_err();
        assert!(matches!(e, CimtError::InvalidParameter { .. }), "{e}");
        for ext in [".npy", ".csv", ".png", ".x3p"] {
            assert!(e.to_string().contains(ext), "{e}");
        }
        assert!(read_surface(&p, Some(1e-6)).is_err());
    }
    assert_eq!(MapFormat::of_path(Path::new("A.X3P")), Some(MapFormat::X3p));
    assert!(listing(d.path()).is_empty());
}

#[test]
fn a_writer_failing_midway_leaves_nothing_behind() {
    let d = tmp();
    let p = d.path().join("out.csv");
    let e = write_atomic(&p, |w| {
        w.write_all(&vec![b'x'; 100_000])?; // more than the buffer: reaches the temp file
        Err(std::io::Error::other("generator failed"))
    })
    .unwrap_err();
    assert!(matches!(e, CimtError::Io { .. }) && e.to_string().contains("generator failed"));
    assert!(
        listing(d.path()).is_empty(),
        "left behind: {:?}",
        listing(d.path())
    );
    // An existing file is left untouched by a failing rewrite.
    fs::write(&p, b"old").unwrap();
    let _ = write_atomic(&p, |w| {
        w.write_all(b"new partial")?;
        Err(std::io::Error::other("boom"))
    });
    assert_eq!(fs::read(&p).unwrap(), b"old");
    assert_eq!(listing(d.path()), ["out.csv"]);
    // A successful write leaves exactly the final file, with ordinary permissions.
    let q = d.path().join("good.npy");
    write_surface(&q, &sines(3, 3)).unwrap();
    assert_eq!(listing(d.path()), ["good.npy", "out.csv"]);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(
            fs::metadata(&q).unwrap().permissions().mode() & 0o777,
            0o644
        );
    }
}

/// Writes `bytes` under a name with `ext` and reads it with the format's reader.
fn read_bytes_as(dir: &Path, ext: &str, bytes: &[u8]) -> cimt::Result<HeightGrid> {
    let p: PathBuf = dir.join(format!("g.{ext}"));
    fs::write(&p, bytes).unwrap();
    io::read_height_grid(&p)
}

#[test]
fn garbage_and_truncated_files_give_errors_not_panics() {
    let d = tmp();
    let s = sines(9, 4);
    let garbage: Vec<u8> = (0..3000u32)
        .map(|k| (k.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    for ext in ["npy", "csv", "png", "x3p"] {
        for g in [
            &b""[..],
            &garbage[..],
            b"\x93NUMPY\x01\x00\xff\xff",
            b"PK\x03\x04",
            b"\x89PNG\r\n\x1a\n",
        ] {
            let r = read_bytes_as(d.path(), ext, g);
            assert!(matches!(r, Err(CimtError::Format { .. })), "{ext}: {r:?}");
        }
        // Every proper prefix of a valid file is refused (csv: cut at a line end is a valid
        // shorter map, so only cuts inside a number or row are required to fail there).
        let p = d.path().join(format!("ok.{ext}"));
        write_surface(&p, &s).unwrap();
        let full = fs::read(&p).unwrap();
        for cut in 0..full.len() {
            let r = read_bytes_as(d.path(), ext, &full[..cut]);
            if ext != "csv" {
                assert!(
                    r.is_err(),
                    "{ext}: prefix of {cut}/{} bytes accepted",
                    full.len()
                );
            }
        }
    }
    // npy headers that lie about the shape are refused before allocating.
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (100000000000, 100000000), }\n";
    b.extend_from_slice(&(h.len() as u16).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    b.extend_from_slice(&[0u8; 64]);
    assert!(matches!(
        read_bytes_as(d.path(), "npy", &b),
        Err(CimtError::Format { .. })
    ));
    // A float32 npy is refused with a format error.
    let h = "{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }\n";
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(h.len() as u16).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    b.extend_from_slice(&[0u8; 32]);
    assert!(matches!(
        read_bytes_as(d.path(), "npy", &b),
        Err(CimtError::Format { .. })
    ));
    // A NaN height (valid NPY) is refused as a format error when building the Surface.
    let q = d.path().join("nan.npy");
    let arr = ndarray::Array2::from_shape_vec((1, 3), vec![0.0, f64::NAN, 1.0]).unwrap();
    ndarray_npy::write_npy(&q, &arr).unwrap();
    let e = read_surface(&q, Some(1e-6)).unwrap_err();
    assert!(
        matches!(e, CimtError::Format { .. }) && e.to_string().contains("finite"),
        "{e}"
    );
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]
        /// Random bytes, and valid files with random bytes overwritten, never panic a reader.
        #[test]
        fn readers_never_panic(noise in proptest::collection::vec(any::<u8>(), 0..600),
                               at in 0usize..4000, ext_k in 0usize..4) {
            let ext = ["npy", "csv", "png", "x3p"][ext_k];
            let d = tmp();
            let _ = read_bytes_as(d.path(), ext, &noise);
            let p = d.path().join(format!("ok.{ext}"));
            write_surface(&p, &sines(5, 3)).unwrap();
            let mut full = fs::read(&p).unwrap();
            let start = at % full.len();
            for (k, b) in noise.iter().enumerate().take(16) {
                if start + k < full.len() {
                    full[start + k] ^= b | 1;
                }
            }
            let _ = read_bytes_as(d.path(), ext, &full);
        }
    }
}
