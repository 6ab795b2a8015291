//! The figure of the mean moving-average reward per condition (the paper's Fig. 5).

use super::summary::{Curves, Summary};
use plotters::prelude::*;

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// An SVG document: one line per condition (mean over robots), a dashed mark at each
/// phase's convergence time.
pub fn reward_figure(summary: &Summary, curves: &Curves) -> String {
    let mut svg = String::new();
    let iterations = curves.curves.iter().map(Vec::len).max().unwrap_or(1).max(2);
    {
        let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
        let drawn = (|| -> Result<(), Box<dyn std::error::Error + '_>> {
            root.fill(&WHITE)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(
                    format!("{}: mean moving-average reward", summary.scenario),
                    ("sans-serif", 22),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(1f64..iterations as f64, -1.05f64..1.05f64)?;
            chart
                .configure_mesh()
                .x_desc("iteration")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{:.1}", y + 0.0))
                .y_desc("reward (moving average)")
                .draw()?;
            for (k, (name, curve)) in curves.names.iter().zip(&curves.curves).enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                let points = curve
                    .iter()
                    .enumerate()
                    .map(|(i, &(m, _))| ((i + 1) as f64, m));
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                let marks = summary
                    .conditions
                    .get(k)
                    .into_iter()
                    .flat_map(|c| &c.convergence);
                for at in marks.filter_map(|p| p.iteration) {
                    chart.draw_series(DashedLineSeries::new(
                        [(at, -1.05), (at, 1.05)],
                        4,
                        4,
                        colour.stroke_width(1),
                    ))?;
                }
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE)
                .draw()?;
            root.present()?;
            Ok(())
        })();
        drawn.expect("drawing into a string cannot fail");
    }
    svg
}
