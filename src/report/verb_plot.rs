//! The verb model's figures, from robot 0's commands in the summary: generated against
//! demonstrated end-effector paths (the paper's Fig. 6) and single-word trajectories in the
//! PCA plane (Fig. 8).

use super::verbs::{CommandSummary, VerbModelSummary};
use crate::verbs::CommandKind;
use plotters::prelude::*;

type Drawn<'a> = Result<(), Box<dyn std::error::Error + 'a>>;

/// A tick label as plotters writes one for a coordinate in metres or principal components
/// (the fewest decimals, one to five, that show it), never `-0.0`.
fn tick(value: &f64) -> String {
    let printer = plotters::data::float::FloatPrettyPrinter {
        allow_scientific: false,
        min_decimal: 1,
        max_decimal: 5,
    };
    super::plot::without_negative_zero(printer.print(*value))
}

/// Bounds of `points` with a margin, never empty.
fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (mut x, mut y) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    for (a, b) in points {
        x = (x.0.min(a), x.1.max(a));
        y = (y.0.min(b), y.1.max(b));
    }
    let pad = |(lo, hi): (f64, f64)| {
        if lo > hi {
            (-1.0, 1.0)
        } else {
            let m = ((hi - lo) * 0.08).max(1e-3);
            (lo - m, hi + m)
        }
    };
    (pad(x), pad(y))
}

/// A point of a path, root frame, projected on a plane.
type Projection = fn(&[f64; 3]) -> (f64, f64);

/// The three projections of an end-effector path: from above (lateral y against forward
/// x), from the front (y against height z) and from the side (x against z), with their axes.
const VIEWS: [(&str, &str, &str, Projection); 3] = [
    ("from above", "y, lateral (m)", "x, forward (m)", |p| {
        (p[1], p[0])
    }),
    ("from the front", "y, lateral (m)", "z, up (m)", |p| {
        (p[1], p[2])
    }),
    ("from the side", "x, forward (m)", "z, up (m)", |p| {
        (p[0], p[2])
    }),
];

/// Fig. 6: for give (top row) and take (bottom row), each trained command's demonstrated path
/// (solid) and the path of the trajectory generated for it (dashed), in three projections,
/// with the legend beside them.
pub fn paths_figure(title: &str, verbs: &VerbModelSummary) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1240, 860)).into_drawing_area();
        let drawn = (|| -> Drawn<'_> {
            root.fill(&WHITE)?;
            let root = root.titled(
                &format!(
                    "{title}: demonstrated (solid) against generated (dashed) end-effector paths"
                ),
                ("sans-serif", 18),
            )?;
            let rows = root.split_evenly((2, 1));
            for (row, verb) in rows.iter().zip(["give", "take"]) {
                let trained: Vec<&CommandSummary> = verbs
                    .commands
                    .iter()
                    .filter(|c| c.kind == CommandKind::Trained && c.words.starts_with(verb))
                    .collect();
                let (plots, key) = row.split_horizontally(1000);
                for (panel, (view, x_desc, y_desc, project)) in
                    plots.split_evenly((1, 3)).iter().zip(VIEWS)
                {
                    let ((x0, x1), (y0, y1)) = bounds(
                        trained
                            .iter()
                            .flat_map(|c| c.path.iter().chain(&c.gesture_path))
                            .map(project),
                    );
                    let mut chart = ChartBuilder::on(panel)
                        .caption(format!("\"{verb}\", {view}"), ("sans-serif", 15))
                        .margin(8)
                        .x_label_area_size(36)
                        .y_label_area_size(52)
                        .build_cartesian_2d(x0..x1, y0..y1)?;
                    chart
                        .configure_mesh()
                        .x_desc(x_desc)
                        .y_desc(y_desc)
                        .x_labels(5)
                        .x_label_formatter(&tick)
                        .y_label_formatter(&tick)
                        .draw()?;
                    for (k, c) in trained.iter().enumerate() {
                        let colour = Palette99::pick(k).to_rgba();
                        chart.draw_series(LineSeries::new(
                            c.gesture_path.iter().map(project),
                            colour.stroke_width(2),
                        ))?;
                        chart.draw_series(DashedLineSeries::new(
                            c.path.iter().map(project),
                            5,
                            4,
                            colour.stroke_width(2),
                        ))?;
                    }
                }
                for (k, c) in trained.iter().enumerate() {
                    let colour = Palette99::pick(k).to_rgba();
                    let y = 40 + 20 * k as i32;
                    key.draw(&PathElement::new([(8, y), (34, y)], colour.stroke_width(3)))?;
                    key.draw(&Text::new(
                        format!(
                            "{} ({:.1} mm)",
                            c.words,
                            c.mean_error_m.unwrap_or(0.0) * 1e3
                        ),
                        (40, y - 7),
                        ("sans-serif", 13),
                    ))?;
                }
            }
            root.present()?;
            Ok(())
        })();
        drawn.expect("drawing into a string cannot fail");
    }
    svg
}

/// Fig. 8: every single-word trajectory as a curve in the plane of the two principal
/// components, nouns in blue, verbs in red, each labelled where it reaches farthest.
pub fn words_figure(title: &str, verbs: &VerbModelSummary) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 650)).into_drawing_area();
        let drawn = (|| -> Drawn<'_> {
            root.fill(&WHITE)?;
            let singles: Vec<&CommandSummary> = verbs
                .commands
                .iter()
                .filter(|c| !c.pca_curve.is_empty())
                .collect();
            let ((x0, x1), (y0, y1)) = bounds(
                singles
                    .iter()
                    .flat_map(|c| c.pca_curve.iter().map(|p| (p[0], p[1]))),
            );
            let silhouette = verbs
                .noun_verb_silhouette
                .map_or_else(|| "n/a".to_owned(), |s| format!("{s:.2}"));
            let mut chart = ChartBuilder::on(&root)
                .caption(
                    format!("{title}: nouns blue, verbs red; silhouette {silhouette}"),
                    ("sans-serif", 17),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc("PC 1")
                .y_desc("PC 2")
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .draw()?;
            // Gestures end where they start, at rest: each label goes where its curve is
            // farthest out, once every curve is drawn.
            let mut labels = Vec::new();
            for c in singles {
                let colour = if c.kind == CommandKind::Verb {
                    RGBColor(214, 39, 40)
                } else {
                    RGBColor(31, 119, 180)
                };
                let curve = c.pca_curve.iter().map(|p| (p[0], p[1]));
                chart.draw_series(LineSeries::new(curve, colour.stroke_width(2)))?;
                let start = c.pca_curve[0];
                let far = c.pca_curve.iter().max_by(|a, b| {
                    let d = |p: &&[f64; 2]| (p[0] - start[0]).hypot(p[1] - start[1]);
                    d(a).total_cmp(&d(b))
                });
                if let Some(end) = far {
                    labels.push((
                        c.words.as_str(),
                        chart.backend_coord(&(end[0], end[1])),
                        colour,
                    ));
                }
            }
            // Each label on a white ground, moved up or down until it covers no other.
            let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
            for (words, (px, py), colour) in labels {
                let (w, h) = (8 * words.chars().count() as i32 + 6, 17);
                let free = |x: i32, y: i32| {
                    y >= 0
                        && y + h <= 650
                        && placed.iter().all(|&(a, b, aw, ah)| {
                            x + w <= a || a + aw <= x || y + h <= b || b + ah <= y
                        })
                };
                let x = (px + 4).min(800 - w).max(0);
                let spot = (0..40)
                    .map(|i| {
                        let step = (i + 1) / 2 * 9;
                        if i % 2 == 0 {
                            py - h + step
                        } else {
                            py - h - step
                        }
                    })
                    .find(|&y| free(x, y))
                    .unwrap_or(py - h);
                placed.push((x, spot, w, h));
                if (spot - (py - h)).abs() > h / 2 {
                    root.draw(&PathElement::new(
                        [(px, py), (x, spot + h / 2)],
                        colour.stroke_width(1),
                    ))?;
                }
                root.draw(&Rectangle::new(
                    [(x, spot), (x + w, spot + h)],
                    WHITE.mix(0.85).filled(),
                ))?;
                root.draw(&Text::new(
                    words.to_owned(),
                    (x + 3, spot + 1),
                    ("sans-serif", 14).into_font().color(&colour),
                ))?;
            }
            root.present()?;
            Ok(())
        })();
        drawn.expect("drawing into a string cannot fail");
    }
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_like_plotters_own_without_negative_zero() {
        assert_eq!(tick(&-0.45), "-0.45");
        assert_eq!(tick(&0.1), "0.1");
        assert_eq!(tick(&1.0), "1.0");
        assert_eq!(tick(&0.0), "0.0");
        assert_eq!(tick(&-0.0), "0.0");
        assert_eq!(tick(&-0.000_000_1), "0.0");
        assert_eq!(tick(&0.123_456_78), "0.12346");
    }
}
