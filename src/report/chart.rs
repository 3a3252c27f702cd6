//! The chart engine: line charts as PNG images (plotters, bitmap backend, an embedded DejaVu
//! Sans font), the crate's only user of plotters. A chart is a list of [`Series`] with an
//! optional shading of time intervals; the legend goes where it hides the fewest drawn
//! segments.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::series::Interval;

/// An sRGB colour of a drawn series.
pub(super) type Colour = RGBColor;

static FONT: Once = Once::new();
const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TTF shipped with the crate; failure here is a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES);
    });
}

/// One drawn line: named ones get a legend entry.
pub(super) struct Series {
    /// The legend entry (empty: none).
    pub name: String,
    /// The (x, y) points, in the axes' units.
    pub points: Vec<(f64, f64)>,
    /// The line colour.
    pub color: Colour,
    /// The line width, px.
    pub width_px: u32,
}

impl Series {
    /// Drawn wide, under the thin series drawn after it: the model's curve stays visible where
    /// the engine's lies on it.
    pub(super) fn thick(mut self) -> Self {
        self.width_px = 5;
        self
    }
}

fn bounds(series: &[Series]) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(a, b) in &s.points {
            x = (x.0.min(a), x.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
    }
    if !y.0.is_finite() {
        y = (0.0, 1.0);
    }
    let pad = |(lo, hi): (f64, f64)| {
        let d = (hi - lo).abs().max(1e-9) * 0.05;
        (lo - d, hi + d)
    };
    (pad(x), pad(y))
}

/// The x and y ranges of a chart: the series' padded bounds, widened on one axis when `equal`
/// so that a metre is as long on both axes of the [`WIDTH_PX`] × [`HEIGHT_PX`] image.
fn axes(series: &[Series], equal: bool) -> ((f64, f64), (f64, f64)) {
    let ((mut x0, mut x1), (mut y0, mut y1)) = bounds(series);
    if equal {
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let half = 0.5 * (x1 - x0).max((y1 - y0) * f64::from(WIDTH_PX) / f64::from(HEIGHT_PX));
        (x0, x1) = (cx - half, cx + half);
        let half_y = half * f64::from(HEIGHT_PX) / f64::from(WIDTH_PX);
        (y0, y1) = (cy - half_y, cy + half_y);
    }
    ((x0, x1), (y0, y1))
}

/// Where the legend may go, most preferred first.
const LEGEND_PLACES: [SeriesLabelPosition; 9] = [
    SeriesLabelPosition::UpperRight,
    SeriesLabelPosition::UpperLeft,
    SeriesLabelPosition::LowerRight,
    SeriesLabelPosition::LowerLeft,
    SeriesLabelPosition::UpperMiddle,
    SeriesLabelPosition::LowerMiddle,
    SeriesLabelPosition::MiddleRight,
    SeriesLabelPosition::MiddleLeft,
    SeriesLabelPosition::MiddleMiddle,
];

/// A pixel rectangle `[x0, y0, x1, y1]`.
type PixelBox = [i32; 4];

/// The legend box at `place` in a plotting area of `area_px` = (width, height), in the area's
/// pixels, laid out as plotters lays out series labels (5 px from the edges).
fn legend_box(place: &SeriesLabelPosition, size_px: (i32, i32), area_px: (i32, i32)) -> PixelBox {
    use SeriesLabelPosition::*;
    let (w, h) = size_px;
    let x = match place {
        UpperLeft | MiddleLeft | LowerLeft => 5,
        UpperMiddle | MiddleMiddle | LowerMiddle => (area_px.0 - w) / 2,
        UpperRight | MiddleRight | LowerRight => area_px.0 - w - 5,
        Coordinate(x, _) => *x,
    };
    let y = match place {
        UpperLeft | UpperMiddle | UpperRight => 5,
        MiddleLeft | MiddleMiddle | MiddleRight => (area_px.1 - h) / 2,
        LowerLeft | LowerMiddle | LowerRight => area_px.1 - h - 5,
        Coordinate(_, y) => *y,
    };
    [x, y, x + w, y + h]
}

/// Whether the segment from `a` to `b` (pixels) touches the box: checked at sub-pixel steps.
fn segment_hits(a: (i32, i32), b: (i32, i32), r: &PixelBox) -> bool {
    let inside = |x: f64, y: f64| {
        x >= f64::from(r[0]) && x <= f64::from(r[2]) && y >= f64::from(r[1]) && y <= f64::from(r[3])
    };
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let steps = (dx.abs().max(dy.abs()) * 2.0).ceil().max(1.0);
    (0..=steps as u32).any(|k| {
        let t = f64::from(k) / steps;
        inside(f64::from(a.0) + t * dx, f64::from(a.1) + t * dy)
    })
}

/// The first of [`LEGEND_PLACES`] where a legend of `size_px` covers the fewest segments of
/// the lines (pixels in the plotting area of `area_px`).
fn legend_place(
    lines_px: &[Vec<(i32, i32)>],
    size_px: (i32, i32),
    area_px: (i32, i32),
) -> SeriesLabelPosition {
    let covered = |place: &SeriesLabelPosition| {
        let r = legend_box(place, size_px, area_px);
        lines_px
            .iter()
            .map(|line| match line.len() {
                0 => 0,
                1 => usize::from(segment_hits(line[0], line[0], &r)),
                _ => line
                    .windows(2)
                    .filter(|w| segment_hits(w[0], w[1], &r))
                    .count(),
            })
            .sum::<usize>()
    };
    LEGEND_PLACES
        .iter()
        .min_by_key(|place| covered(place))
        .cloned()
        .unwrap_or(SeriesLabelPosition::UpperRight)
}

/// The size in pixels of the legend of these labels, as plotters sizes it: the text block plus
/// a 30 px line sample and a 10 px margin all round.
fn legend_size_px(labels: &[&str], font: &TextStyle) -> (i32, i32) {
    let mut text = MultiLineText::<_, &str>::new((0, 0), font);
    for l in labels {
        text.push_line(*l);
    }
    let (w, h) = text
        .estimate_dimension()
        .unwrap_or((200, 20 * labels.len() as i32));
    (w + 30 + 2 * 10, h + 2 * 10)
}

/// Index ranges of the polyline `px` (pixels) with no turn sharper than 120° inside them;
/// consecutive runs share their corner point. Plotters joins the segments of a wide stroke with
/// miters, w / (2 cos(turn / 2)) long: at most the width up to 120°, but at a reversal (the
/// curve turning back within a pixel or two, as at a jump) far past the data, across the chart
/// and its labels. Drawn run by run, such a corner gets square ends instead.
fn smooth_runs(px: &[(i32, i32)]) -> Vec<std::ops::Range<usize>> {
    let mut runs = Vec::new();
    let mut start = 0;
    let mut last: Option<(i32, i32)> = None;
    for i in 1..px.len() {
        let d = (px[i].0 - px[i - 1].0, px[i].1 - px[i - 1].1);
        if d == (0, 0) {
            continue;
        }
        if let Some(a) = last {
            let dot = f64::from(a.0 * d.0 + a.1 * d.1);
            let norms =
                f64::from(a.0 * a.0 + a.1 * a.1).sqrt() * f64::from(d.0 * d.0 + d.1 * d.1).sqrt();
            if dot < -0.5 * norms {
                runs.push(start..i);
                start = i - 1;
            }
        }
        last = Some(d);
    }
    runs.push(start..px.len().max(start));
    runs
}

/// A chart of `chart`: f64 axes on the bitmap backend.
type Chart<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Each series' points in the plotting area's pixels.
fn pixel_lines(c: &Chart<'_>, series: &[Series]) -> Vec<Vec<(i32, i32)>> {
    let base = c.plotting_area().get_base_pixel();
    series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .map(|p| {
                    let (x, y) = c.backend_coord(p);
                    (x - base.0, y - base.1)
                })
                .collect()
        })
        .collect()
}

/// Draws the series (their pixel polylines `lines_px`) in order, each named one with its
/// legend entry. Unnamed series get no legend entry; empty named ones add only a legend entry.
/// A wide series is drawn run by run, split at its sharp turns (see [`smooth_runs`]).
fn draw_lines(
    c: &mut Chart<'_>,
    series: Vec<Series>,
    lines_px: &[Vec<(i32, i32)>],
    path: &Path,
) -> Result<()> {
    let io = |e: &dyn std::fmt::Display| Error::write(path, format!("plot: {e}"));
    for (s, px) in series.into_iter().zip(lines_px) {
        let (color, width) = (s.color, s.width_px);
        // A one-pixel line has no joins to miter: it is drawn whole.
        let whole = 0..s.points.len();
        let runs = if width > 1 {
            smooth_runs(px)
        } else {
            vec![whole]
        };
        for run in &runs[1..] {
            c.draw_series(LineSeries::new(
                s.points[run.clone()].iter().copied(),
                color.stroke_width(width),
            ))
            .map_err(|e| io(&e))?;
        }
        let drawn = c
            .draw_series(LineSeries::new(
                s.points[runs[0].clone()].iter().copied(),
                color.stroke_width(width),
            ))
            .map_err(|e| io(&e))?;
        if !s.name.is_empty() {
            drawn.label(s.name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
            });
        }
    }
    Ok(())
}

/// Draws `series` (in order, the first under the rest) over the intervals of `shade` into the
/// [`WIDTH_PX`] × [`HEIGHT_PX`] PNG `path`, with `equal` scales on both axes or not.
pub(super) fn chart(
    path: &Path,
    title: &str,
    xl: &str,
    yl: &str,
    series: Vec<Series>,
    shade: &[Interval],
    equal: bool,
) -> Result<()> {
    register_font();
    let mut rgb = vec![0u8; (WIDTH_PX * HEIGHT_PX * 3) as usize];
    // The backend borrows the pixels until it is dropped, before they are encoded.
    {
        let io = |e: &dyn std::fmt::Display| Error::write(path, format!("plot: {e}"));
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| io(&e))?;
        let ((x0, x1), (y0, y1)) = axes(&series, equal);
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| io(&e))?;
        c.configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| io(&e))?;
        // Shading clipped to the drawn range: an interval past it (the model's slip after an engine
        // run that stopped early) maps to pixels beyond i32 and overflows plotters.
        for iv in shade.iter().filter(|iv| iv.end_s > x0 && iv.start_s < x1) {
            c.draw_series(std::iter::once(Rectangle::new(
                [(iv.start_s.max(x0), y0), (iv.end_s.min(x1), y1)],
                RGBColor(255, 200, 200).mix(0.5).filled(),
            )))
            .map_err(|e| io(&e))?;
        }
        // The legend goes where it covers the fewest drawn segments, so it hides no data it can avoid.
        let lines_px = pixel_lines(&c, &series);
        let font: TextStyle = ("sans-serif", 14).into_font().into();
        let labels: Vec<&str> = series
            .iter()
            .filter(|s| !s.name.is_empty())
            .map(|s| s.name.as_str())
            .collect();
        let (area_w, area_h) = c.plotting_area().dim_in_pixel();
        let place = legend_place(
            &lines_px,
            legend_size_px(&labels, &font),
            (area_w as i32, area_h as i32),
        );
        draw_lines(&mut c, series, &lines_px, path)?;
        c.configure_series_labels()
            .position(place)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(font)
            .draw()
            .map_err(|e| io(&e))?;
        root.present().map_err(|e| io(&e))?;
    }
    encode_png(path, &rgb)
}

/// The chart's size, px.
const WIDTH_PX: u32 = 1100;
const HEIGHT_PX: u32 = 650;

/// The RGB pixels of `rgb` into the PNG `path`, every row with the Paeth filter. The default
/// (what `image::save_buffer` does) tries all five filters on every row and keeps the best
/// guess: measured with callgrind on the paper run's five charts, 0.61 G instructions for files
/// 2.5 % smaller than Paeth's alone.
fn encode_png(path: &Path, rgb: &[u8]) -> Result<()> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let io = |e: &dyn std::fmt::Display| Error::write(path, format!("plot: {e}"));
    let file = std::fs::File::create(path).map_err(|e| io(&e))?;
    let mut w = std::io::BufWriter::new(file);
    PngEncoder::new_with_quality(&mut w, CompressionType::Fast, FilterType::Paeth)
        .write_image(rgb, WIDTH_PX, HEIGHT_PX, image::ColorType::Rgb8)
        .map_err(|e| io(&e))?;
    std::io::Write::flush(&mut w).map_err(|e| io(&e))
}

pub(super) const BLUE: Colour = RGBColor(40, 90, 220);
pub(super) const ORANGE: Colour = RGBColor(240, 130, 20);
pub(super) const GREEN: Colour = RGBColor(30, 150, 60);
pub(super) const PURPLE: Colour = RGBColor(140, 60, 170);

/// Black: plotters' own.
pub(super) const BLACK: Colour = plotters::style::colors::BLACK;

const PALETTE: [RGBColor; 6] = [
    BLUE,
    ORANGE,
    GREEN,
    PURPLE,
    RGBColor(200, 40, 40),
    RGBColor(90, 90, 90),
];

/// A line chart of named (x, y) series, for sweeps.
pub(crate) fn xy_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<(String, Vec<(f64, f64)>)>,
) -> Result<()> {
    let series = series
        .into_iter()
        .enumerate()
        .map(|(k, (name, points))| Series {
            name,
            points,
            color: PALETTE[k % PALETTE.len()],
            width_px: 2,
        })
        .collect();
    chart(path, title, x_label, y_label, series, &[], false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wide_line_is_split_at_its_sharp_turns_only() {
        // A gentle bend, a 100° turn, a reversal (a jump up and back), a right angle after a
        // repeated pixel, and a reversal after another repeated pixel.
        let px = [
            (0, 0),
            (10, 1),
            (20, 3),
            (21, -40),
            (22, 4),
            (22, 4),
            (30, 5),
            (30, 20),
            (30, 20),
            (31, 0),
        ];
        assert_eq!(smooth_runs(&px), vec![0..4, 3..9, 8..10]);
        assert_eq!(smooth_runs(&[]), vec![0..0]);
        assert_eq!(smooth_runs(&[(1, 1)]), vec![0..1]);
    }

    #[test]
    fn legend_avoids_the_corner_with_data() {
        let area = (1000, 600);
        let size = (200, 100);
        // A line across the top right: the legend goes elsewhere (upper left is next).
        let top_right = vec![vec![(700, 20), (990, 20)]];
        assert_eq!(
            legend_place(&top_right, size, area),
            SeriesLabelPosition::UpperLeft
        );
        // A segment crossing the upper-right box without a point in it still counts.
        let through = vec![vec![(900, 0), (900, 599)]];
        assert_ne!(
            legend_place(&through, size, area),
            SeriesLabelPosition::UpperRight
        );
        // Nothing drawn: the first preference.
        assert_eq!(
            legend_place(&[], size, area),
            SeriesLabelPosition::UpperRight
        );
    }

    #[test]
    fn legend_box_matches_plotters_layout() {
        let b = legend_box(&SeriesLabelPosition::LowerRight, (200, 100), (1000, 600));
        assert_eq!(b, [795, 495, 995, 595]);
    }

    /// The encoder loses nothing: a chart's pixels (every colour, with the noise of an
    /// anti-aliased line) decode from the PNG it writes as they were.
    #[test]
    fn the_png_holds_the_pixels_it_was_given() {
        let mut rgb = vec![255u8; (WIDTH_PX * HEIGHT_PX * 3) as usize];
        let mut x: u32 = 12345;
        for (i, v) in rgb.iter_mut().enumerate().filter(|(i, _)| i % 7 < 3) {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            *v = (x >> 16) as u8 ^ (i as u8);
        }
        let dir = std::env::temp_dir().join(format!("cosim-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.png");
        encode_png(&path, &rgb).unwrap();
        let back = image::open(&path).unwrap().to_rgb8();
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(back.dimensions(), (WIDTH_PX, HEIGHT_PX));
        assert!(back.as_raw() == &rgb, "decoded pixels differ");
    }
}
