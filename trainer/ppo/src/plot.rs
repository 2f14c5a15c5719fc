//! A small PNG line-plot rasteriser (written by hand on top of the `png` encoder, so logging needs no
//! font or drawing library): a grid of panels, each with a title, axes, "nice" ticks with numeric labels,
//! several coloured polylines and a legend. Text uses a built-in 3×5 pixel font drawn at 2× (upper-case
//! letters, digits and `. - _ / : + ( ) %`; lower case is drawn as upper case, anything else as a space).

use std::path::Path;

use crate::Error;

/// One line: its legend label and (x, y) points; non-finite y values break the line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One panel of the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub title: String,
    pub series: Vec<Series>,
}

const PALETTE: [[u8; 3]; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

fn glyph(c: char) -> [&'static str; 5] {
    match c.to_ascii_uppercase() {
        '0' => ["###", "#.#", "#.#", "#.#", "###"],
        '1' => [".#.", "##.", ".#.", ".#.", "###"],
        '2' => ["###", "..#", "###", "#..", "###"],
        '3' => ["###", "..#", "###", "..#", "###"],
        '4' => ["#.#", "#.#", "###", "..#", "..#"],
        '5' => ["###", "#..", "###", "..#", "###"],
        '6' => ["###", "#..", "###", "#.#", "###"],
        '7' => ["###", "..#", "..#", "..#", "..#"],
        '8' => ["###", "#.#", "###", "#.#", "###"],
        '9' => ["###", "#.#", "###", "..#", "###"],
        'A' => [".#.", "#.#", "###", "#.#", "#.#"],
        'B' => ["##.", "#.#", "##.", "#.#", "##."],
        'C' => [".##", "#..", "#..", "#..", ".##"],
        'D' => ["##.", "#.#", "#.#", "#.#", "##."],
        'E' => ["###", "#..", "##.", "#..", "###"],
        'F' => ["###", "#..", "##.", "#..", "#.."],
        'G' => [".##", "#..", "#.#", "#.#", ".##"],
        'H' => ["#.#", "#.#", "###", "#.#", "#.#"],
        'I' => ["###", ".#.", ".#.", ".#.", "###"],
        'J' => ["..#", "..#", "..#", "#.#", ".#."],
        'K' => ["#.#", "#.#", "##.", "#.#", "#.#"],
        'L' => ["#..", "#..", "#..", "#..", "###"],
        'M' => ["#.#", "###", "###", "#.#", "#.#"],
        'N' => ["##.", "#.#", "#.#", "#.#", "#.#"],
        'O' => [".#.", "#.#", "#.#", "#.#", ".#."],
        'P' => ["##.", "#.#", "##.", "#..", "#.."],
        'Q' => [".#.", "#.#", "#.#", "##.", ".##"],
        'R' => ["##.", "#.#", "##.", "#.#", "#.#"],
        'S' => [".##", "#..", ".#.", "..#", "##."],
        'T' => ["###", ".#.", ".#.", ".#.", ".#."],
        'U' => ["#.#", "#.#", "#.#", "#.#", "###"],
        'V' => ["#.#", "#.#", "#.#", "#.#", ".#."],
        'W' => ["#.#", "#.#", "###", "###", "#.#"],
        'X' => ["#.#", "#.#", ".#.", "#.#", "#.#"],
        'Y' => ["#.#", "#.#", ".#.", ".#.", ".#."],
        'Z' => ["###", "..#", ".#.", "#..", "###"],
        '.' => ["...", "...", "...", "...", ".#."],
        '-' => ["...", "...", "###", "...", "..."],
        '_' => ["...", "...", "...", "...", "###"],
        '/' => ["..#", "..#", ".#.", "#..", "#.."],
        ':' => ["...", ".#.", "...", ".#.", "..."],
        '+' => ["...", ".#.", "###", ".#.", "..."],
        '(' => [".#.", "#..", "#..", "#..", ".#."],
        ')' => [".#.", "..#", "..#", "..#", ".#."],
        '%' => ["#.#", "..#", ".#.", "#..", "#.#"],
        _ => ["...", "...", "...", "...", "..."],
    }
}

const SCALE: usize = 2;
const CHAR_W: usize = 4 * SCALE;
const CHAR_H: usize = 5 * SCALE;

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Canvas {
    fn new(w: usize, h: usize) -> Self {
        Self { w, h, px: vec![255; w * h * 3] }
    }
    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = (y as usize * self.w + x as usize) * 3;
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }
    fn line(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: [u8; 3], thick: bool) {
        // Bresenham; `thick` also draws the pixel below each point.
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            self.set(x, y, c);
            if thick {
                self.set(x, y + 1, c);
                self.set(x + 1, y, c);
            }
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }
    fn text(&mut self, x: i64, y: i64, s: &str, c: [u8; 3]) {
        for (k, ch) in s.chars().enumerate() {
            let g = glyph(ch);
            for (r, row) in g.iter().enumerate() {
                for (col, b) in row.bytes().enumerate() {
                    if b == b'#' {
                        for dy in 0..SCALE {
                            for dx in 0..SCALE {
                                let px = x + (k * CHAR_W + col * SCALE + dx) as i64;
                                self.set(px, y + (r * SCALE + dy) as i64, c);
                            }
                        }
                    }
                }
            }
        }
    }
    fn text_width(s: &str) -> usize {
        s.chars().count() * CHAR_W
    }
}

/// Tick positions at 1, 2 or 5 × 10^k covering [lo, hi] with about `target` ticks.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    // Round to the step's decimals so that 3 × 0.01 prints and compares as 0.03.
    let decimals = (-step.log10().floor()).max(0.0) as i32 + 1;
    let p = 10f64.powi(decimals);
    (first..=last).map(|k| (k as f64 * step * p).round() / p).collect()
}

/// Short numeric label: up to 4 significant digits, exponent form outside [1e-2, 1e5).
pub fn format_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-2..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Renders `panels` in a grid of `columns` columns, each `panel_w × panel_h` pixels, into a PNG at `path`.
pub fn render_png(path: &Path, panels: &[Panel], columns: usize, panel_w: usize, panel_h: usize) -> Result<(), Error> {
    if panels.is_empty() || columns == 0 || panel_w < 200 || panel_h < 150 {
        return Err(Error::InvalidConfig("plot needs ≥ 1 panel, ≥ 1 column and panels of at least 200×150".into()));
    }
    let rows = panels.len().div_ceil(columns);
    let mut cv = Canvas::new(columns * panel_w, rows * panel_h);
    for (p, panel) in panels.iter().enumerate() {
        let (ox, oy) = ((p % columns * panel_w) as i64, (p / columns * panel_h) as i64);
        draw_panel(&mut cv, ox, oy, panel_w as i64, panel_h as i64, panel);
    }
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, cv.w as u32, cv.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(|e| Error::Io(format!("PNG header: {e}")))?;
        w.write_image_data(&cv.px).map_err(|e| Error::Io(format!("PNG data: {e}")))?;
    }
    crate::checkpoint::write_atomically(path, &bytes)
}

fn draw_panel(cv: &mut Canvas, ox: i64, oy: i64, w: i64, h: i64, panel: &Panel) {
    let black = [0, 0, 0];
    let grey = [225, 225, 225];
    let (left, right, top) = (ox + 70, ox + w - 10, oy + 24);
    let legend_rows = panel.series.len() as i64;
    let bottom = oy + h - 24 - legend_rows * (CHAR_H as i64 + 4);
    cv.text(ox + 8, oy + 6, &panel.title, black);
    let pts = panel.series.iter().flat_map(|s| s.points.iter()).filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() || bottom <= top + 20 {
        cv.text(left + 10, top + 20, "NO DATA", black);
        return;
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        let pad = y0.abs().max(1.0) * 0.05;
        y0 -= pad;
        y1 += pad;
    } else {
        let pad = (y1 - y0) * 0.05;
        y0 -= pad;
        y1 += pad;
    }
    let sx = |x: f64| left + ((x - x0) / (x1 - x0) * (right - left) as f64).round() as i64;
    let sy = |y: f64| bottom - ((y - y0) / (y1 - y0) * (bottom - top) as f64).round() as i64;
    for t in nice_ticks(y0, y1, 5) {
        let y = sy(t);
        cv.line((left, y), (right, y), grey, false);
        let label = format_tick(t);
        cv.text(left - 6 - Canvas::text_width(&label) as i64, y - CHAR_H as i64 / 2, &label, black);
    }
    for t in nice_ticks(x0, x1, 6) {
        let x = sx(t);
        cv.line((x, top), (x, bottom), grey, false);
        let label = format_tick(t);
        cv.text(x - Canvas::text_width(&label) as i64 / 2, bottom + 5, &label, black);
    }
    cv.line((left, top), (left, bottom), black, false);
    cv.line((left, bottom), (right, bottom), black, false);
    for (k, s) in panel.series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let mut prev: Option<(i64, i64)> = None;
        for &(x, y) in &s.points {
            if !(x.is_finite() && y.is_finite()) {
                prev = None;
                continue;
            }
            let p = (sx(x), sy(y));
            if let Some(q) = prev {
                cv.line(q, p, c, true);
            } else {
                cv.set(p.0, p.1, c);
            }
            prev = Some(p);
        }
        let ly = bottom + 22 + k as i64 * (CHAR_H as i64 + 4);
        for dy in 0..CHAR_H as i64 {
            cv.line((left, ly + dy), (left + 14, ly + dy), c, false);
        }
        cv.text(left + 20, ly, &s.label, black);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_labels() {
        assert_eq!(nice_ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(nice_ticks(-0.013, 0.04, 5), vec![0.0, 0.02, 0.04]);
        assert_eq!(nice_ticks(0.0, 0.05, 5), vec![0.0, 0.01, 0.02, 0.03, 0.04, 0.05]);
        assert_eq!(format_tick(2.5), "2.5");
        assert_eq!(format_tick(-20.0), "-20");
        assert_eq!(format_tick(250000.0), "2.5e5");
    }

    #[test]
    fn renders_a_png_with_lines_in_the_series_colour() {
        let dir = std::env::temp_dir().join(format!("mappo-plot-{}", std::process::id()));
        let path = dir.join("p.png");
        let panel = Panel {
            title: "Leg mean return".into(),
            series: vec![Series { label: "return".into(), points: (0..50).map(|i| (i as f64, (i as f64).sqrt())).collect() }],
        };
        render_png(&path, &[panel.clone(), panel], 2, 320, 200).unwrap();
        let dec = png::Decoder::new(std::fs::File::open(&path).unwrap());
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (640, 200));
        let blue = buf.chunks_exact(3).filter(|p| p == &PALETTE[0]).count();
        assert!(blue > 200, "{blue} line pixels");
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(render_png(&path, &[], 1, 320, 200).is_err());
    }
}
