//! The trainer's figures (training curves, play traces, the experiments' figures), drawn with `plotters` into a PNG and an SVG of the same drawing: line charts with
//! mean ± std bands, heat maps and violins. Axis labels carry units; colours are the Tableau 10 palette, so up
//! to ten series stay distinguishable. Text is limited to the embedded font's characters (printable ASCII and
//! `± ² · × ω → −`).

use crate::render::gif::{register_font, FONT_NAME};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Tableau 10: distinguishable series colours.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Something drawn the same way on any plotters backend.
pub trait Figure {
    /// Pixel size (the SVG uses the same units).
    fn size(&self) -> (u32, u32);
    /// Draws onto `area`.
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

fn draw_error<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing: {e:?}")
}

/// Writes `stem.png` and `stem.svg`; returns both paths.
pub fn save(figure: &impl Figure, stem: &Path) -> Result<[PathBuf; 2], String> {
    register_font()?;
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let (w, h) = figure.size();
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        area.fill(&WHITE).map_err(draw_error)?;
        figure.draw(&area)?;
        area.present().map_err(draw_error)?;
    }
    write_png(&png, w, h, &rgb)?;
    {
        let area = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(draw_error)?;
        figure.draw(&area)?;
        area.present().map_err(|e| format!("writing {}: {e:?}", svg.display()))?;
    }
    Ok([png, svg])
}

/// Encodes 8-bit RGB pixels as a PNG file.
fn write_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("creating {}: {e}", path.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| format!("writing {}: {e}", path.display()))?;
    writer.write_image_data(rgb).map_err(|e| format!("writing {}: {e}", path.display()))
}

/// One line of a chart, optionally with a band (e.g. mean ± std over seeds).
#[derive(Clone, Debug, Default)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Palette index.
    pub colour: usize,
    /// The line.
    pub points: Vec<(f64, f64)>,
    /// `(x, low, high)` of the band, if any.
    pub band: Vec<(f64, f64, f64)>,
    /// Dashed (e.g. a reference).
    pub dashed: bool,
}

/// One chart of lines.
#[derive(Clone, Debug, Default)]
pub struct LinePanel {
    /// Title above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line>,
    /// Vertical markers `(x, label)` (e.g. a push).
    pub markers: Vec<(f64, String)>,
}

/// Charts stacked vertically, each with its own axes.
#[derive(Clone, Debug, Default)]
pub struct LineFigure {
    /// The charts, top to bottom.
    pub panels: Vec<LinePanel>,
    /// Width [px].
    pub width: u32,
    /// Height of one chart [px].
    pub panel_height: u32,
}

fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

impl Figure for LineFigure {
    fn size(&self) -> (u32, u32) {
        (self.width, self.panel_height * self.panels.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let areas = area.split_evenly((self.panels.len().max(1), 1));
        for (panel, a) in self.panels.iter().zip(areas) {
            let xs = panel.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0).chain(l.band.iter().map(|b| b.0)));
            let (x0, x1) = range_of(xs);
            let ys = panel
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1).chain(l.band.iter().flat_map(|b| [b.1, b.2])));
            let (y0, y1) = range_of(ys);
            let mut chart = ChartBuilder::on(&a)
                .caption(&panel.title, (FONT_NAME, 18))
                .margin(8)
                .x_label_area_size(38)
                .y_label_area_size(62)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(draw_error)?;
            chart
                .configure_mesh()
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .label_style((FONT_NAME, 13))
                .axis_desc_style((FONT_NAME, 14))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(draw_error)?;
            for l in &panel.lines {
                let colour = PALETTE[l.colour % PALETTE.len()];
                if !l.band.is_empty() {
                    let mut polygon: Vec<(f64, f64)> = l.band.iter().map(|b| (b.0, b.2)).collect();
                    polygon.extend(l.band.iter().rev().map(|b| (b.0, b.1)));
                    chart
                        .draw_series(std::iter::once(Polygon::new(polygon, colour.mix(0.18).filled())))
                        .map_err(draw_error)?;
                }
                let style = ShapeStyle::from(&colour).stroke_width(2);
                let pts: Vec<(f64, f64)> =
                    l.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
                if pts.len() == 1 {
                    // A line needs two points: a lone one is drawn as a dot, so that its legend entry shows.
                    chart.draw_series(std::iter::once(Circle::new(pts[0], 4, colour.filled()))).map_err(draw_error)?;
                }
                if l.dashed {
                    chart
                        .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                        .map_err(draw_error)?
                        .label(&l.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, style))
                        .map_err(draw_error)?
                        .label(&l.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
                }
            }
            for (x, label) in &panel.markers {
                let style = ShapeStyle::from(&BLACK.mix(0.6)).stroke_width(1);
                chart.draw_series(DashedLineSeries::new(vec![(*x, y0), (*x, y1)], 4, 4, style)).map_err(draw_error)?;
                chart
                    .draw_series(std::iter::once(Text::new(label.clone(), (*x, y1), (FONT_NAME, 13).into_font())))
                    .map_err(draw_error)?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font((FONT_NAME, 13))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(draw_error)?;
        }
        Ok(())
    }
}

/// One heat map: `values[row][col]`, rows along y (bottom to top), columns along x (left to right).
#[derive(Clone, Debug, Default)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// The cells, `values[iy][ix]`.
    pub values: Vec<Vec<f64>>,
    /// Range of x (cell centres of the first and last column).
    pub x_range: (f64, f64),
    /// Range of y.
    pub y_range: (f64, f64),
}

/// Heat maps side by side with shared axis labels and a colour scale from 0 (dark) to 1 (light).
#[derive(Clone, Debug, Default)]
pub struct HeatMapFigure {
    /// The maps, left to right.
    pub maps: Vec<HeatMap>,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Width of one map's panel [px].
    pub panel_size: u32,
}

/// Viridis-like colour of `v` in [0, 1].
fn scale_colour(v: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
    let k = STOPS.iter().position(|s| s.0 >= v).unwrap_or(STOPS.len() - 1).max(1);
    let (a, b) = (STOPS[k - 1], STOPS[k]);
    let t = (v - a.0) / (b.0 - a.0);
    let c = |i: usize| (a.1[i] + t * (b.1[i] - a.1[i])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

impl Figure for HeatMapFigure {
    fn size(&self) -> (u32, u32) {
        (self.panel_size * self.maps.len().max(1) as u32 + 90, self.panel_size)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (maps_area, bar_area) = area.split_horizontally(self.panel_size * self.maps.len().max(1) as u32);
        let areas = maps_area.split_evenly((1, self.maps.len().max(1)));
        for (m, a) in self.maps.iter().zip(areas) {
            let ny = m.values.len().max(1);
            let nx = m.values.first().map_or(1, Vec::len).max(1);
            let dx = if nx > 1 { (m.x_range.1 - m.x_range.0) / (nx - 1) as f64 } else { 1.0 };
            let dy = if ny > 1 { (m.y_range.1 - m.y_range.0) / (ny - 1) as f64 } else { 1.0 };
            let (x0, x1) = (m.x_range.0 - dx / 2.0, m.x_range.1 + dx / 2.0);
            let (y0, y1) = (m.y_range.0 - dy / 2.0, m.y_range.1 + dy / 2.0);
            let mut chart = ChartBuilder::on(&a)
                .caption(&m.title, (FONT_NAME, 17))
                .margin(8)
                .x_label_area_size(38)
                .y_label_area_size(50)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(draw_error)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style((FONT_NAME, 13))
                .axis_desc_style((FONT_NAME, 14))
                .draw()
                .map_err(draw_error)?;
            let cells = m.values.iter().enumerate().flat_map(|(iy, row)| {
                row.iter().enumerate().map(move |(ix, &v)| {
                    let (cx, cy) = (m.x_range.0 + ix as f64 * dx, m.y_range.0 + iy as f64 * dy);
                    Rectangle::new(
                        [(cx - dx / 2.0, cy - dy / 2.0), (cx + dx / 2.0, cy + dy / 2.0)],
                        scale_colour(v).filled(),
                    )
                })
            });
            chart.draw_series(cells).map_err(draw_error)?;
        }
        // The colour scale.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(36)
            .margin_bottom(46)
            .margin_right(8)
            .y_label_area_size(44)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(draw_error)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style((FONT_NAME, 12))
            .y_desc("survival")
            .axis_desc_style((FONT_NAME, 13))
            .draw()
            .map_err(draw_error)?;
        bar.draw_series((0..100).map(|k| {
            let v = k as f64 / 100.0;
            Rectangle::new([(0.0, v), (1.0, v + 0.01)], scale_colour(v + 0.005).filled())
        }))
        .map_err(draw_error)?;
        Ok(())
    }
}

/// Violins: per group, the kernel density of its samples mirrored about the group's axis, with the median
/// and the 25–75 % range marked.
#[derive(Clone, Debug, Default)]
pub struct ViolinFigure {
    /// Title.
    pub title: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// `(label, samples)` per group, left to right.
    pub groups: Vec<(String, Vec<f64>)>,
    /// Size [px].
    pub size: (u32, u32),
}

/// The `p`-quantile (0–1) of sorted samples, linearly interpolated.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

/// Gaussian kernel density of `sorted` at `y`, Silverman's bandwidth.
fn density(sorted: &[f64], bandwidth: f64, y: f64) -> f64 {
    let norm = 1.0 / (sorted.len() as f64 * bandwidth * (2.0 * std::f64::consts::PI).sqrt());
    sorted.iter().map(|&s| (-0.5 * ((y - s) / bandwidth).powi(2)).exp()).sum::<f64>() * norm
}

impl Figure for ViolinFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let sorted: Vec<Vec<f64>> = self
            .groups
            .iter()
            .map(|(_, s)| {
                let mut v: Vec<f64> = s.iter().copied().filter(|x| x.is_finite()).collect();
                v.sort_by(f64::total_cmp);
                v
            })
            .collect();
        let (y0, y1) = range_of(sorted.iter().flat_map(|s| [quantile(s, 0.0), quantile(s, 1.0)]));
        let n = self.groups.len().max(1);
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FONT_NAME, 18))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), y0..y1)
            .map_err(draw_error)?;
        let labels: Vec<String> = self.groups.iter().map(|g| g.0.clone()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() {
                    labels[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .y_desc(&self.y_label)
            .label_style((FONT_NAME, 13))
            .axis_desc_style((FONT_NAME, 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(draw_error)?;
        for (k, s) in sorted.iter().enumerate() {
            if s.len() < 2 {
                continue;
            }
            let colour = PALETTE[k % PALETTE.len()];
            let n_s = s.len() as f64;
            let mean = s.iter().sum::<f64>() / n_s;
            let sd = (s.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n_s).sqrt();
            let iqr = quantile(s, 0.75) - quantile(s, 0.25);
            let spread = sd.min(iqr / 1.34).max(1e-9 * (1.0 + mean.abs()));
            let bandwidth = 0.9 * spread * n_s.powf(-0.2);
            let (lo, hi) = (quantile(s, 0.0), quantile(s, 1.0));
            let ys: Vec<f64> = (0..=120).map(|i| lo + (hi - lo) * i as f64 / 120.0).collect();
            let d: Vec<f64> = ys.iter().map(|&y| density(s, bandwidth, y)).collect();
            let peak = d.iter().copied().fold(0.0, f64::max).max(1e-300);
            let x = k as f64;
            let mut poly: Vec<(f64, f64)> = ys.iter().zip(&d).map(|(&y, &v)| (x + 0.42 * v / peak, y)).collect();
            poly.extend(ys.iter().zip(&d).rev().map(|(&y, &v)| (x - 0.42 * v / peak, y)));
            chart.draw_series(std::iter::once(Polygon::new(poly, colour.mix(0.45).filled()))).map_err(draw_error)?;
            let (q1, med, q3) = (quantile(s, 0.25), quantile(s, 0.5), quantile(s, 0.75));
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.04, q1), (x + 0.04, q3)],
                    BLACK.mix(0.75).filled(),
                )))
                .map_err(draw_error)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x - 0.12, med), (x + 0.12, med)],
                    ShapeStyle::from(&WHITE).stroke_width(3),
                )))
                .map_err(draw_error)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate() {
        let s = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(quantile(&s, 0.0), 0.0);
        assert_eq!(quantile(&s, 1.0), 3.0);
        assert!((quantile(&s, 0.5) - 1.5).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn every_figure_writes_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("figures-test-{}", std::process::id()));
        let line = LineFigure {
            panels: vec![LinePanel {
                title: "t".into(),
                x_label: "x [s]".into(),
                y_label: "y [m]".into(),
                lines: vec![Line {
                    label: "a".into(),
                    colour: 0,
                    points: vec![(0.0, 0.0), (1.0, 1.0)],
                    band: vec![(0.0, -0.1, 0.1), (1.0, 0.9, 1.1)],
                    dashed: false,
                }],
                markers: vec![(0.5, "push".into())],
            }],
            width: 400,
            panel_height: 200,
        };
        let heat = HeatMapFigure {
            maps: vec![HeatMap {
                title: "m".into(),
                values: vec![vec![0.0, 1.0], vec![0.5, 0.25]],
                x_range: (-1.0, 1.0),
                y_range: (-1.0, 1.0),
            }],
            x_label: "x".into(),
            y_label: "y".into(),
            panel_size: 200,
        };
        let violin = ViolinFigure {
            title: "v".into(),
            y_label: "M [N·m]".into(),
            groups: vec![("a".into(), (0..50).map(|i| i as f64).collect()), ("b".into(), vec![1.0, 2.0, 2.5])],
            size: (300, 200),
        };
        for (name, paths) in [
            ("line", save(&line, &dir.join("line")).unwrap()),
            ("heat", save(&heat, &dir.join("heat")).unwrap()),
            ("violin", save(&violin, &dir.join("violin")).unwrap()),
        ] {
            let png = std::fs::read(&paths[0]).unwrap();
            assert_eq!(&png[1..4], b"PNG", "{name}");
            let svg = std::fs::read_to_string(&paths[1]).unwrap();
            assert!(svg.contains("<svg"), "{name}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
