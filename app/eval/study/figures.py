"""The study's figures as SVG line charts, drawn from the data by hand.

Why by hand: Plotly's static export needs kaleido, which needs a Chrome binary at run time and a new
dependency in pyproject.toml; a line chart of a few series is a few dozen SVG elements, the same bytes on
every machine, and the document shows it as an image beside the table that holds its numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import escape

WIDTH, HEIGHT = 800, 360
LEFT, RIGHT, TOP, BOTTOM = 64, 300, 40, 52  # margins: the legend sits in the right one


@dataclass(frozen=True)
class Series:
    """One line: its name in the legend, its colour, and a y value (or None: no point) per x."""

    name: str
    colour: str
    values: list[float | None]
    dashed: bool = False


def _nice_top(value: float) -> float:
    """A round number at or above `value` for the top of the y axis."""
    if value <= 0:
        return 1.0
    step = 10 ** len(str(int(value))) / 10 if value >= 1 else 0.1
    for factor in (1, 2, 2.5, 5, 10):
        if value <= step * factor:
            return step * factor
    return value


def line_chart(
    title: str, x_label: str, y_label: str, xs: list[int], series: list[Series], y_top: float | None = None
) -> str:
    """An SVG line chart: the xs evenly spaced and labelled (each series a few pixels aside, so equal lines
    show), y from 0 to `y_top` (else a round number over
    the largest value), one polyline with markers per series, a legend on the right."""
    values = [v for s in series for v in s.values if v is not None]
    top = y_top if y_top is not None else _nice_top(max(values, default=1.0))
    plot_w, plot_h = WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM

    def px(i: int) -> float:
        return LEFT + (plot_w * (i + 0.5) / len(xs) if xs else 0.0)

    def py(v: float) -> float:
        return TOP + plot_h * (1.0 - min(max(v, 0.0), top) / top)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{WIDTH / 2:.0f}" y="22" text-anchor="middle" font-size="14">{escape(title)}</text>',
    ]
    for k in range(5):
        v = top * k / 4
        y = py(v)
        out.append(f'<line x1="{LEFT}" y1="{y:.1f}" x2="{LEFT + plot_w}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{LEFT - 6}" y="{y + 4:.1f}" text-anchor="end">{v:g}</text>')
    for i, x in enumerate(xs):
        out.append(f'<text x="{px(i):.1f}" y="{TOP + plot_h + 18}" text-anchor="middle">{x}</text>')
    out.append(
        f'<line x1="{LEFT}" y1="{TOP + plot_h}" x2="{LEFT + plot_w}" y2="{TOP + plot_h}" stroke="#444"/>'
        f'<line x1="{LEFT}" y1="{TOP}" x2="{LEFT}" y2="{TOP + plot_h}" stroke="#444"/>'
    )
    out.append(
        f'<text x="{LEFT + plot_w / 2:.0f}" y="{HEIGHT - 12}" text-anchor="middle">{escape(x_label)}</text>'
        f'<text x="16" y="{TOP + plot_h / 2:.0f}" text-anchor="middle" '
        f'transform="rotate(-90 16 {TOP + plot_h / 2:.0f})">{escape(y_label)}</text>'
    )
    for n, s in enumerate(series):
        dash = ' stroke-dasharray="6 4"' if s.dashed else ""
        shift = 4.0 * (n - (len(series) - 1) / 2)  # lines that coincide stay visible side by side
        points = [(px(i) + shift, py(v)) for i, v in enumerate(s.values) if v is not None]
        if len(points) > 1:
            path = " ".join(f"{cx:.1f},{cy:.1f}" for cx, cy in points)
            out.append(f'<polyline points="{path}" fill="none" stroke="{s.colour}" stroke-width="2"{dash}/>')
        for cx, cy in points:
            out.append(f'<circle cx="{cx:.1f}" cy="{cy:.1f}" r="3.5" fill="{s.colour}"/>')
        ly = TOP + 10 + 20 * n
        lx = LEFT + plot_w + 14
        out.append(
            f'<line x1="{lx}" y1="{ly}" x2="{lx + 24}" y2="{ly}" stroke="{s.colour}" stroke-width="2"{dash}/>'
            f'<text x="{lx + 30}" y="{ly + 4}">{escape(s.name)}</text>'
        )
    out.append("</svg>")
    return "\n".join(out) + "\n"
