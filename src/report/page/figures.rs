//! The report's figures as SVG documents (plotters): reward curves with their spread, the
//! caregiver's absences and the convergence marks, bars with error bars, histograms, and
//! measures against a swept axis. Legends are the page's, beside each figure, so that none
//! covers a curve.

use super::super::plot::{PALETTE, tick_label};
use plotters::prelude::*;

type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A figure's whole drawing area.
type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The colour of series `k`, and whether it is drawn dashed (every series past the tenth).
pub fn series_style(k: usize) -> (RGBColor, bool) {
    (PALETTE[k % PALETTE.len()], k >= PALETTE.len())
}

/// `colour` as CSS.
pub fn css(colour: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", colour.0, colour.1, colour.2)
}

const GREY: RGBColor = RGBColor(110, 110, 110);
const FONT: &str = "sans-serif";

/// Draws into an SVG string of `size` pixels.
fn svg(size: (u32, u32), draw: impl FnOnce(&Area) -> Drawn) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        let drawn = root
            .fill(&WHITE)
            .map_err(Into::into)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present().map_err(Into::into));
        drawn.expect("drawing into a string cannot fail");
    }
    out
}

/// Decimals that tell apart ticks about a tenth of `range` apart (0 to 4).
fn decimals_for(range: f64) -> usize {
    let step = range / 10.0;
    if step >= 1.0 || step <= 0.0 {
        0
    } else {
        ((-step.log10()).ceil() as usize).min(4)
    }
}

/// Writes `text` centred under the backend point `(x, y)`, `gap` pixels below it, at `size`
/// pixels (its width estimated at about half the size per character).
fn label_below(root: &Area, (x, y): (i32, i32), gap: i32, text: &str, size: u32) -> Drawn {
    let width = (size as i32 / 2 + 1) * text.chars().count() as i32;
    root.draw(&Text::new(
        text.to_owned(),
        (x - width / 2, y + gap),
        (FONT, size),
    ))?;
    Ok(())
}

/// A mean curve with its spread, as the reward figure draws it.
pub struct Band<'a> {
    /// Per iteration (from 1): mean and the band's half-width.
    pub curve: &'a [(f64, f64)],
    /// Where the band comes from, for the y axis.
    pub y_label: &'a str,
}

/// A vertical mark at an iteration, labelled.
pub struct Mark {
    /// Iteration (from 1).
    pub at: f64,
    /// Its label.
    pub label: String,
}

/// Fig. 5: the mean moving-average reward with a band of one sd, grey spans where the
/// caregiver is away, a labelled line at each of the caregiver's comings and goings and a
/// dashed, labelled line at each phase's convergence.
pub fn reward(band: &Band, absent: &[(u32, u32)], changes: &[Mark], converged: &[Mark]) -> String {
    let n = band.curve.len().max(2) as f64;
    svg((860, 420), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .margin_top(40)
            .x_label_area_size(42)
            .y_label_area_size(56)
            .build_cartesian_2d(1f64..n, -1.05f64..1.05f64)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .x_desc("iteration")
            .y_desc(band.y_label)
            .x_label_formatter(&|x| tick_label(*x, 0))
            .y_label_formatter(&|y| tick_label(*y, 1))
            .draw()?;
        for &(start, end) in absent {
            chart.draw_series([Rectangle::new(
                [
                    (f64::from(start) - 0.5, -1.05),
                    (f64::from(end) + 0.5, 1.05),
                ],
                RGBColor(200, 200, 200).mix(0.35).filled(),
            )])?;
        }
        let colour = PALETTE[0];
        let upper = band
            .curve
            .iter()
            .enumerate()
            .map(|(i, &(m, s))| ((i + 1) as f64, m + s));
        let lower = band
            .curve
            .iter()
            .enumerate()
            .rev()
            .map(|(i, &(m, s))| ((i + 1) as f64, m - s));
        let outline: Vec<(f64, f64)> = upper
            .chain(lower)
            .map(|(x, y)| (x, y.clamp(-1.05, 1.05)))
            .collect();
        chart.draw_series([Polygon::new(outline, colour.mix(0.22).filled())])?;
        let mean = band
            .curve
            .iter()
            .enumerate()
            .map(|(i, &(m, _))| ((i + 1) as f64, m));
        chart.draw_series(LineSeries::new(mean, colour.stroke_width(2)))?;
        for mark in changes {
            chart.draw_series(LineSeries::new(
                [(mark.at, -1.05), (mark.at, 1.05)],
                GREY.stroke_width(2),
            ))?;
        }
        for mark in converged {
            chart.draw_series(DashedLineSeries::new(
                [(mark.at, -1.05), (mark.at, 1.05)],
                5,
                4,
                PALETTE[3].stroke_width(2),
            ))?;
        }
        // Labels above the plot, in two rows so that neighbours do not collide.
        let mut labels: Vec<(f64, &str, RGBColor)> = changes
            .iter()
            .map(|m| (m.at, m.label.as_str(), GREY))
            .chain(
                converged
                    .iter()
                    .map(|m| (m.at, m.label.as_str(), PALETTE[3])),
            )
            .collect();
        labels.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut ends = [i32::MIN; 2];
        for (at, text, colour) in labels {
            let (x, _) = chart.backend_coord(&(at, 1.05));
            let width = 7 * text.len() as i32;
            let left = (x - width / 2).max(4);
            let row = usize::from(ends[0] > left - 6);
            ends[row] = left + width;
            let y = 6 + 15 * row as i32;
            root.draw(&Text::new(
                text.to_owned(),
                (left, y),
                (FONT, 13).into_font().color(&colour),
            ))?;
        }
        Ok(())
    })
}

/// One bar of the vocabulary figure: nouns and verbs stacked, an error bar on the total.
pub struct VocabularyBar<'a> {
    /// Condition.
    pub name: &'a str,
    /// Mean nouns.
    pub nouns: f64,
    /// Mean verbs.
    pub verbs: f64,
    /// Sd of the total.
    pub sd: f64,
}

/// Fig. 7: vocabulary per condition, nouns and verbs stacked, error bars of one sd.
pub fn vocabulary(bars: &[VocabularyBar]) -> String {
    let top = bars
        .iter()
        .map(|b| b.nouns + b.verbs + b.sd)
        .fold(1.0, f64::max)
        * 1.15;
    let n = bars.len().max(1);
    svg((160 + 150 * n as u32, 380), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .x_label_area_size(42)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..n as f64, 0f64..top)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("grounded words per robot")
            .y_label_formatter(&|y| tick_label(*y, 0))
            .draw()?;
        for (i, b) in bars.iter().enumerate() {
            let x = i as f64;
            let (left, right) = (x + 0.2, x + 0.8);
            chart.draw_series([
                Rectangle::new([(left, 0.0), (right, b.nouns)], PALETTE[0].filled()),
                Rectangle::new(
                    [(left, b.nouns), (right, b.nouns + b.verbs)],
                    PALETTE[1].filled(),
                ),
            ])?;
            let total = b.nouns + b.verbs;
            let (lo, hi) = ((total - b.sd).max(0.0), total + b.sd);
            chart.draw_series([
                PathElement::new([(x + 0.5, lo), (x + 0.5, hi)], BLACK.stroke_width(2)),
                PathElement::new([(x + 0.42, lo), (x + 0.58, lo)], BLACK.stroke_width(2)),
                PathElement::new([(x + 0.42, hi), (x + 0.58, hi)], BLACK.stroke_width(2)),
            ])?;
            label_below(root, chart.backend_coord(&(x + 0.5, 0.0)), 8, b.name, 13)?;
        }
        Ok(())
    })
}

/// Bars of counts over labelled bins.
pub fn histogram(bins: &[(String, f64)], x_label: &str, y_label: &str) -> String {
    let n = bins.len().max(1);
    let top = bins.iter().map(|b| b.1).fold(0.0, f64::max).max(1.0) * 1.1;
    let every = n.div_ceil(12);
    svg((700, 320), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .x_label_area_size(46)
            .y_label_area_size(64)
            .build_cartesian_2d(0f64..n as f64, 0f64..top)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .disable_x_mesh()
            .x_labels(0)
            .x_desc(x_label)
            .y_desc(y_label)
            .y_label_formatter(&|y| tick_label(*y, decimals_for(top)))
            .draw()?;
        for (i, (label, count)) in bins.iter().enumerate() {
            let x = i as f64;
            chart.draw_series([Rectangle::new(
                [(x + 0.1, 0.0), (x + 0.9, *count)],
                PALETTE[0].filled(),
            )])?;
            if i % every == 0 {
                label_below(root, chart.backend_coord(&(x + 0.5, 0.0)), 6, label, 11)?;
            }
        }
        Ok(())
    })
}

/// A measure against a swept axis: one line per series, over the axis's values in order.
pub fn sweep(axis: &[String], series: &[(String, Vec<Option<f64>>)], y_label: &str) -> String {
    let n = axis.len().max(2);
    let values = series.iter().flat_map(|(_, v)| v.iter().flatten().copied());
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let (lo, hi) = if lo > hi {
        (0.0, 1.0)
    } else {
        let pad = ((hi - lo) * 0.1).max(0.05 * hi.abs()).max(1e-3);
        (lo - pad, hi + pad)
    };
    svg((640, 320), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.3f64..(n - 1) as f64 + 0.3, lo..hi)?;
        let decimals = decimals_for(hi - lo);
        chart
            .configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .disable_x_mesh()
            .x_labels(0)
            .y_desc(y_label)
            .y_label_formatter(&|y| tick_label(*y, decimals))
            .draw()?;
        for (i, value) in axis.iter().enumerate() {
            label_below(root, chart.backend_coord(&(i as f64, lo)), 8, value, 12)?;
        }
        for (k, (_, values)) in series.iter().enumerate() {
            let (colour, dashed) = series_style(k);
            let points: Vec<(f64, f64)> = values
                .iter()
                .enumerate()
                .filter_map(|(i, v)| v.map(|v| (i as f64, v)))
                .collect();
            if dashed {
                chart.draw_series(DashedLineSeries::new(
                    points.iter().copied(),
                    6,
                    4,
                    colour.stroke_width(2),
                ))?;
            } else {
                chart.draw_series(LineSeries::new(
                    points.iter().copied(),
                    colour.stroke_width(2),
                ))?;
            }
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        }
        Ok(())
    })
}
