"""The Content-Security-Policy every page is sent with: our own origin only, and no inline script.

Scripts live in static files, so `script-src 'self'` holds without nonces. Plotly's stylesheet is served as a
file (see assets.plotly_css) rather than injected, so `style-src 'self'` holds as well; Plotly still sets
element styles through the CSSOM, which CSP does not restrict.

Plotly's WebGL traces (scattergl) compile their shaders with eval, so they need 'unsafe-eval'. It stays off by
default, and the figures draw large runs as light SVG instead; ROUTEWRIGHT_WEB_WEBGL=1 allows eval and turns
WebGL on for runs of 1,000+ stops.
"""

from __future__ import annotations

from app.config import get_settings


def webgl_allowed() -> bool:
    """Whether pages allow eval for Plotly's WebGL traces (off unless ROUTEWRIGHT_WEB_WEBGL=1)."""
    return get_settings().web_webgl


def content_security_policy(allow_eval: bool = False) -> str:
    """Our origin only; no inline script or style; eval only when asked for (see above)."""
    script = "script-src 'self'" + (" 'unsafe-eval'" if allow_eval else "")
    return "; ".join(
        [
            "default-src 'none'",
            script,
            "style-src 'self'",
            "img-src 'self' data: blob:",
            "font-src 'self'",
            "connect-src 'self'",
            "worker-src 'self' blob:",
            "form-action 'self'",
            "base-uri 'none'",
            "frame-ancestors 'none'",
            "object-src 'none'",
        ]
    )


def page_headers() -> dict[str, str]:
    """The headers of one HTML response."""
    return {
        "Content-Security-Policy": content_security_policy(webgl_allowed()),
        "X-Content-Type-Options": "nosniff",
        "Referrer-Policy": "same-origin",
        "X-Frame-Options": "DENY",
    }
