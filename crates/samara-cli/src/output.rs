//! Output files, each written atomically (temporary file, then rename).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

/// Writes `bytes` to `path` atomically: a temporary sibling, synced, then a rename and a sync
/// of the folder (so after a power loss the file is either whole or absent). A failed write
/// removes its temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    write_synced_temp(path, bytes)?;
    let tmp = temp_path(path);
    let placed = fs::rename(&tmp, path)
        .with_context(|| format!("renaming into {}", path.display()))
        .and_then(|()| if durable() { sync_dir(dir) } else { Ok(()) });
    if placed.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    placed
}

/// Writes `bytes` to the temporary sibling of `path` ([`temp_path`]) and syncs it (unless
/// `SAMARA_NO_FSYNC`), for a caller that renames several files into place with one sync of
/// their folder. A failed write removes its temporary file.
pub fn write_synced_temp(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let written = (|| -> Result<()> {
        let mut f = fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("writing {}", tmp.display()))?;
        if durable() {
            f.sync_all()
                .with_context(|| format!("syncing {}", tmp.display()))?;
        }
        Ok(())
    })();
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// The temporary sibling `path` is written to before its rename: `.NAME.PID.tmp`.
pub fn temp_path(path: &Path) -> PathBuf {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

/// Where an earlier file at `path` is moved just before a new one replaces it, to be removed
/// after: `.NAME.PID.replaced.tmp` (a temporary name to [`is_temp`]).
pub fn replaced_path(path: &Path) -> PathBuf {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    dir.join(format!(".{name}.{}.replaced.tmp", std::process::id()))
}

/// True for the name of a temporary file of [`temp_path`] or [`replaced_path`] (of any
/// process).
pub fn is_temp(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(".tmp")
}

/// Removes this process's temporary files for `names` in `dir` (after a failed write): the
/// new files ([`temp_path`]) and the earlier ones moved aside for them ([`replaced_path`]).
pub fn remove_temps_of(dir: &Path, names: &[&str]) {
    for n in names {
        let path = dir.join(n);
        let _ = fs::remove_file(temp_path(&path));
        let _ = fs::remove_file(replaced_path(&path));
    }
}

/// Removes the temporary files of `names` in `dir` that other processes left (the
/// [`temp_path`] and [`replaced_path`] forms, `.NAME.PID.tmp` and `.NAME.PID.replaced.tmp`,
/// with a PID not this process's): what a run killed while it wrote, or while it swapped an
/// earlier run for its own, leaves behind. Only names of that exact form go, so a user's own
/// dot-files stay; one that cannot be removed is left.
pub fn remove_stale_temps_of(dir: &Path, names: &[&str]) {
    let own = std::process::id().to_string();
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|file| {
            names.iter().any(|n| {
                let Some(rest) = file
                    .strip_prefix('.')
                    .and_then(|f| f.strip_prefix(n))
                    .and_then(|f| f.strip_prefix('.'))
                else {
                    return false;
                };
                let pid = rest
                    .strip_suffix(".replaced.tmp")
                    .or_else(|| rest.strip_suffix(".tmp"));
                pid.is_some_and(|p| {
                    !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()) && p != own
                })
            })
        })
        .for_each(|file| {
            let _ = fs::remove_file(dir.join(file));
        });
}

/// Whether finished files and their folders are synced to the disk (default yes;
/// `SAMARA_NO_FSYNC=1` turns it off, for scratch file systems and to measure its cost).
pub fn durable() -> bool {
    static DURABLE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *DURABLE.get_or_init(|| std::env::var_os("SAMARA_NO_FSYNC").is_none_or(|v| v == "0"))
}

/// Syncs a folder, so the renames into it survive a power loss.
pub fn sync_dir(dir: &Path) -> Result<()> {
    fs::File::open(dir)
        .and_then(|d| d.sync_all())
        .with_context(|| format!("syncing the folder {}", dir.display()))
}

/// Appends `v` to `out` in its shortest round-trip form (`1.8608695025355e-11`, not 28 digits
/// of zeros), whole numbers below 2^53 without a fraction (`3`, not `3.0`): the text of `ryu`
/// (its tests' reference) with that `.0` dropped, formatted by `zmij` (130 instructions a
/// float where `ryu` takes 290: the trajectory CSV's millions of floats). Both give the
/// shortest round-trip digits, nearest the exact value, in the same notation (plain from 1e-5
/// to below 1e16); they differ only in the sign of a positive exponent (`1e+16`, `ryu`:
/// `1e16`), which is dropped here.
pub fn push_shortest(v: f64, buf: &mut zmij::Buffer, out: &mut Vec<u8>) {
    let s = buf.format(v).as_bytes();
    if v.abs() < 9.0e15 {
        // a whole number below 2^53 ends in `.0` (only such a number does: the digits are the
        // shortest that round-trip); NaN fails the test and goes below
        match s {
            [head @ .., b'.', b'0'] => out.extend_from_slice(head),
            _ => out.extend_from_slice(s),
        }
    } else {
        // 9e15 to 1e16 is written `9000000000000000.0` by both, kept as it is; from 1e16 on the
        // exponent's `+` goes (NaN and inf are `NaN`, `inf`, `-inf` in both)
        out.extend(s.iter().copied().filter(|&c| c != b'+'));
    }
}

/// `v` as `ryu` writes it (shortest round-trip digits; whole numbers keep their fraction,
/// `3.0`; `NaN`, `inf`, `-inf`), formatted by `zmij` as [`push_shortest`] is, with the `+` of a
/// positive exponent dropped (`1e+16`, `ryu`: `1e16`). The summary tables' CSV cells.
pub fn float_text(v: f64, buf: &mut zmij::Buffer) -> String {
    buf.format(v).replace('+', "")
}

/// A table as CSV text with a header row; floats in shortest round-trip form.
pub fn csv_bytes(names: &[&str], columns: &[Vec<f64>]) -> Result<Vec<u8>> {
    let n = columns.first().map_or(0, Vec::len);
    let mut out = csv_header(names)?;
    out.reserve(n * columns.len() * 12);
    let mut buf = zmij::Buffer::new();
    for i in 0..n {
        push_csv_row(&mut out, columns.iter().map(|c| c[i]), &mut buf);
    }
    Ok(out)
}

/// The header row of a CSV table (names quoted where CSV needs it).
pub fn csv_header(names: &[&str]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(names)?;
    Ok(w.into_inner()?)
}

/// Appends one CSV row of floats to `out`: [`push_shortest`] for each, comma-separated, and a
/// newline (the bytes the `csv` crate writes for the same fields: a number needs no quotes).
pub fn push_csv_row(
    out: &mut Vec<u8>,
    values: impl IntoIterator<Item = f64>,
    buf: &mut zmij::Buffer,
) {
    for (k, v) in values.into_iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        push_shortest(v, buf, out);
    }
    out.push(b'\n');
}

/// Tables of fewer rows than this are written uncompressed: creating a zstd compressor for
/// each column costs more than a small table saves (most of a short study run's own cost).
pub const SMALL_TABLE_ROWS: usize = 4096;

/// The compression of a Parquet table of about `rows` rows: none for a small table, else
/// zstd at `level`.
///
/// # Errors
/// An invalid zstd level.
pub fn compression_for(rows: usize, level: i32) -> Result<Compression> {
    Ok(if rows < SMALL_TABLE_ROWS {
        Compression::UNCOMPRESSED
    } else {
        Compression::ZSTD(ZstdLevel::try_new(level)?)
    })
}

/// samara's Parquet settings: zstd level 3 and the file's key-value metadata.
pub fn writer_properties(metadata: &[(&str, String)]) -> Result<WriterProperties> {
    Ok(WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(3)?))
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.to_string(), v.clone()))
                .collect(),
        ))
        .build())
}

/// A progress bar titled `name` over `n` runs (hidden unless `show`).
pub fn progress_bar(n: usize, name: &str, show: bool) -> indicatif::ProgressBar {
    let bar = if show {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>24} [{bar:30}] {pos}/{len} runs {elapsed} eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix(name.to_string());
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference [`push_shortest`] is tested against: `ryu`'s text, whole numbers below
    /// 2^53 without their `.0`.
    fn shortest(v: f64, buf: &mut ryu::Buffer) -> &str {
        if v.fract() == 0.0 && v.abs() < 9.0e15 {
            // exact: |v| < 2^53, so the integer is the same number
            let s = buf.format(v);
            return s.strip_suffix(".0").unwrap_or(s);
        }
        buf.format(v)
    }

    #[test]
    fn shortest_round_trips_and_drops_the_fraction_of_whole_numbers() {
        let mut b = ryu::Buffer::new();
        for (v, text) in [
            (3.0, "3"),
            (-0.0, "-0"),
            (20.0, "20"),
            (0.001, "0.001"),
            (1.8608695025355e-11, "1.8608695025355e-11"),
            (1e15, "1000000000000000"),
        ] {
            assert_eq!(shortest(v, &mut b), text);
        }
        for v in [
            0.1,
            1.0 / 3.0,
            -2.5e-300,
            123456789.0,
            9.5e15,
            1e300,
            f64::MAX,
        ] {
            assert_eq!(
                shortest(v, &mut b).parse::<f64>().unwrap().to_bits(),
                v.to_bits()
            );
        }
    }

    /// Values of every kind a trajectory or a test can hold, and random bit patterns.
    fn awkward_values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            -5e-324,
            f64::from_bits(0x000f_ffff_ffff_ffff), // the largest subnormal
            9.0e15,
            -9.0e15,
            9007199254740992.0,
            9007199254740993.0,
            9999999999999998.0,
            1e16,
            0.001,
            20.0,
            0.1 + 0.2,
        ];
        // powers of ten and their neighbours: where the notations change
        for e in -330..=310 {
            let p = 10f64.powi(e);
            v.extend([
                p,
                -p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits().saturating_sub(1)),
            ]);
        }
        // whole numbers, halves and integer-like values near 2^53
        for i in 0..20_000u64 {
            v.push(i as f64);
            v.push(-(i as f64) * 0.5);
            v.push((9.0e15 - 10_000.0) + i as f64);
            v.push((1u64 << 53) as f64 + (i * 2) as f64);
        }
        // a xorshift stream: log-uniform magnitudes 1e-12..1e20 with both signs, decimal
        // fractions (times like 18.432000000000002), and raw bit patterns
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..350_000 {
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let m = 10f64.powf(-12.0 + 32.0 * u);
            v.push(if next() & 1 == 0 { m } else { -m });
            v.push((next() % 100_000) as f64 * 0.001);
            v.push(f64::from_bits(next()));
        }
        v
    }

    /// The bytes of a table as the `csv` crate writes it, each float by [`shortest`].
    fn csv_reference(names: &[&str], columns: &[Vec<f64>]) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(names).unwrap();
        let mut buf = ryu::Buffer::new();
        for i in 0..columns.first().map_or(0, Vec::len) {
            for c in columns {
                w.write_field(shortest(c[i], &mut buf)).unwrap();
            }
            w.write_record(None::<&[u8]>).unwrap();
        }
        w.into_inner().unwrap()
    }

    #[test]
    fn csv_bytes_writes_what_the_csv_crate_writes() {
        let v = awkward_values();
        let third = v.len() / 3;
        let columns: Vec<Vec<f64>> = v.chunks(third).take(3).map(<[f64]>::to_vec).collect();
        let names = ["t", "a name, with a comma", "say \"hi\""];
        let ours = csv_bytes(&names, &columns).unwrap();
        assert_eq!(ours, csv_reference(&names, &columns));
        assert!(ours.starts_with(b"t,\"a name, with a comma\",\"say \"\"hi\"\"\"\n"));
        // one column, and no rows
        let one = vec![v[..1000].to_vec()];
        assert_eq!(
            csv_bytes(&["x"], &one).unwrap(),
            csv_reference(&["x"], &one)
        );
        let empty = vec![Vec::new(), Vec::new()];
        assert_eq!(csv_bytes(&["x", "y"], &empty).unwrap(), b"x,y\n");
    }

    #[test]
    fn push_shortest_writes_the_bytes_of_shortest() {
        let (mut r, mut z) = (ryu::Buffer::new(), zmij::Buffer::new());
        let mut out = Vec::new();
        let mut checked = 0;
        for v in awkward_values() {
            out.clear();
            push_shortest(v, &mut z, &mut out);
            assert_eq!(
                std::str::from_utf8(&out).unwrap(),
                shortest(v, &mut r),
                "{v:e} (bits {:#x})",
                v.to_bits()
            );
            checked += 1;
        }
        assert!(checked > 1_000_000, "{checked}");
    }

    #[test]
    fn float_text_writes_the_bytes_of_ryu() {
        let (mut r, mut z) = (ryu::Buffer::new(), zmij::Buffer::new());
        let mut checked = 0;
        for v in awkward_values() {
            assert_eq!(
                float_text(v, &mut z),
                r.format(v),
                "{v:e} (bits {:#x})",
                v.to_bits()
            );
            checked += 1;
        }
        assert!(checked > 1_000_000, "{checked}");
        // whole numbers keep their fraction, unlike the trajectory CSV's
        assert_eq!(float_text(3.0, &mut z), "3.0");
        assert_eq!(float_text(1e16, &mut z), "1e16");
    }
}
