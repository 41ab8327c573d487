//! A figure's files: the PNG drawn into an RGB buffer and encoded, then the SVG drawn from
//! what that drawing kept.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

use super::content::Figure;
use super::layout::draw_figure;
use super::memo::{Memo, Pass};
use super::style::register_fonts;

/// The figure drawn into an RGB buffer (8 bits a channel, row by row), as the PNG holds it,
/// and what that drawing leaves for the SVG's.
pub(super) fn rgb(fig: &Figure) -> Result<(Vec<u8>, Memo)> {
    let (w, h) = fig.size;
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    let mut memo = Memo::default();
    draw_figure(
        BitMapBackend::with_buffer(&mut buf, fig.size).into_drawing_area(),
        fig,
        Pass::First(&mut memo),
    )
    .map_err(|e| anyhow!("{e}"))?;
    Ok((buf, memo))
}

/// An RGB buffer as PNG: fast deflate, the filter chosen row by row (the `image` crate's
/// default, which plotters used). Measured on the reproduction's 58 figures: one filter for
/// every row ("up") costs 0.6 times as much for files 2.6 times larger (36 MB, not 14);
/// no filter and zlib level 1 cost the same for 8.8 MB.
fn png_bytes(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = enc.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}

/// Writes `stem.png` and `stem.svg` in `dir`.
pub fn save(dir: &Path, stem: &str, fig: &Figure) -> Result<()> {
    register_fonts();
    std::fs::create_dir_all(dir)?;
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let tmp_png = dir.join(format!(".{stem}.tmp.png"));
    let tmp_svg = dir.join(format!(".{stem}.tmp.svg"));
    let (image, memo) = rgb(fig)
        .and_then(|(buf, memo)| Ok((png_bytes(&buf, fig.size)?, memo)))
        .map_err(|e| anyhow!("drawing {stem}.png: {e}"))?;
    std::fs::write(&tmp_png, image)?;
    let svg_area = SVGBackend::new(&tmp_svg, fig.size).into_drawing_area();
    draw_figure(svg_area, fig, Pass::Again(&memo))
        .map_err(|e| anyhow!("drawing {stem}.svg: {e}"))?;
    std::fs::rename(&tmp_png, &png)?;
    std::fs::rename(&tmp_svg, &svg)?;
    Ok(())
}
