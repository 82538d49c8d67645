/* The figures (routes, cost history, a fleet's timelines), drawn with Plotly from a run's view (GET /runs/{id}/view.json).
   Labels reach Plotly escaped: Plotly reads a few HTML-like tags in text, so "<" is sent as "&lt;". */
"use strict";
window.RW = window.RW || {};

(function (RW) {
  var PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
                 "#7f7f7f", "#bcbd22"];
  var HUGE = 3000; // past this many places, routes are drawn as lines only (one SVG path each)
  var CONFIG = {responsive: true, displaylogo: false, showLink: false, showSendToCloud: false,
                modeBarButtonsToRemove: ["select2d", "lasso2d"]};

  function esc(text) {
    return String(text).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
  }
  RW.plotText = esc;

  function config() {
    return Object.assign({topojsonURL: document.body.dataset.topojsonUrl}, CONFIG);
  }

  function geoMap(view) {
    return view.coords === "geo" && document.body.dataset.topojson === "1";
  }

  function hover(p) {
    var lines = [(p.depot ? "Depot " : "") + esc(p.label)];
    if (p.order > 0 && !p.depot) lines.push("Stop " + p.order + " of route " + p.route);
    else if (p.depot) lines.push(p.order === 0 ? "Start of route " + p.route : "End of route " + p.route);
    if (p.leg !== null && p.leg !== undefined) lines.push("Leg " + RW.num(p.leg));
    if (p.arrival !== null && p.arrival !== undefined) lines.push("Arrives " + RW.num(p.arrival));
    if (p.load !== null && p.load !== undefined) lines.push("Load " + RW.num(p.load));
    return lines.join("<br>");
  }

  /** WebGL (scattergl) draws many thousands of points smoothly, but Plotly's WebGL code compiles shaders with
      eval, which our CSP forbids unless the server allows it (body data-webgl="1"); SVG is used otherwise. */
  RW.webgl = function () { return document.body.dataset.webgl === "1"; };

  function trace(view, xs, ys, extra) {
    var base;
    if (geoMap(view)) base = {type: "scattergeo", lon: xs, lat: ys};
    else base = {type: view.large && RW.webgl() ? "scattergl" : "scatter", x: xs, y: ys};
    return Object.assign(base, extra);
  }

  /** By road: the area's streets from the extract, one grey trace (ways joined by gaps) under the routes. */
  function streetTrace(view) {
    var xs = [], ys = [];
    (view.streets || []).forEach(function (way) {
      way.forEach(function (q) { xs.push(q[0]); ys.push(q[1]); });
      xs.push(null); ys.push(null);
    });
    return trace(view, xs, ys, {name: "Streets", mode: "lines", hoverinfo: "skip", showlegend: false,
                                connectgaps: false, line: {color: "#c8c3b8", width: 1}, meta: {streets: true}});
  }

  function routeTraces(view) {
    var traces = view.streets && view.streets.length ? [streetTrace(view)] : [];
    var visited = {};
    view.routes.forEach(function (route, i) {
      var pts = route.points.filter(function (p) { return p.px !== null && p.py !== null; });
      pts.forEach(function (p) { visited[p.label] = true; });
      var color = PALETTE[i % PALETTE.length];
      var road = route.road && route.road.length > 1;
      if (road) {  // by road: the line follows the roads, the stops are drawn on it
        traces.push(trace(view, route.road.map(function (q) { return q[0]; }),
                          route.road.map(function (q) { return q[1]; }), {
          name: "Route " + route.number + " · " + RW.num(route.cost) + " by road",
          mode: "lines", hoverinfo: "skip", line: {color: color, width: 3}, meta: {route: route.number, road: true}
        }));
      }
      traces.push(trace(view, pts.map(function (p) { return p.px; }), pts.map(function (p) { return p.py; }), {
        name: "Route " + route.number + (route.vehicle ? " · " + esc(route.vehicle) : "") + " · " + RW.num(route.cost),
        showlegend: !road,
        mode: road ? (view.large ? "markers" : "markers+text") :
              view.large ? (view.locations.length > HUGE ? "lines" : "lines+markers") : "lines+markers+text",
        text: pts.map(function (p) {
          if (p.depot) return "";
          return view.locations.length <= 25 ? p.order + " " + esc(p.label) : String(p.order);
        }),
        textposition: "top center",
        hovertext: pts.map(hover),
        hoverinfo: "text",
        line: {color: color, width: view.large ? 1 : 2},
        marker: {color: color, size: view.large ? 4 : 8},
        meta: {route: route.number}
      }));
    });
    var others = view.locations.filter(function (l) { return !l.depot && !visited[l.label] && l.px !== null; });
    if (others.length) {
      traces.push(trace(view, others.map(function (l) { return l.px; }), others.map(function (l) { return l.py; }), {
        name: view.routes.length ? "Not visited" : "Stops",
        mode: view.large ? "markers" : "markers+text",
        text: view.large ? undefined : others.map(function (l) { return esc(l.label); }),
        textposition: "top center",
        hovertext: others.map(function (l) { return esc(l.label); }),
        hoverinfo: "text",
        marker: {color: "#888", size: view.large ? 4 : 8, symbol: "circle-open"}
      }));
    }
    var depots = view.locations.filter(function (l) { return l.depot && l.px !== null; });
    if (depots.length) {
      traces.push(trace(view, depots.map(function (l) { return l.px; }), depots.map(function (l) { return l.py; }), {
        name: "Depot",
        mode: "markers+text",
        text: depots.map(function (l) { return esc(l.label); }),
        textposition: "bottom center",
        hovertext: depots.map(function (l) { return "Depot " + esc(l.label); }),
        hoverinfo: "text",
        marker: {color: "#111", size: 14, symbol: "square", line: {color: "#fff", width: 1.5}}
      }));
    }
    return traces;
  }

  /** Map ranges around the places with a margin, so the route does not touch the frame. */
  function bounds(locations, streets) {
    var lons = locations.map(function (l) { return l.px; }), lats = locations.map(function (l) { return l.py; });
    var lo = [Math.min.apply(null, lons), Math.max.apply(null, lons)];
    var la = [Math.min.apply(null, lats), Math.max.apply(null, lats)];
    // a run by road is at street scale: a margin of a few hundred metres, not half a degree
    var pad = Math.max(streets ? 0.003 : 0.5, 0.2 * Math.max(lo[1] - lo[0], la[1] - la[0]));
    return {lonaxis: {range: [Math.max(-180, lo[0] - 2 * pad), Math.min(180, lo[1] + 2 * pad)]},
            lataxis: {range: [Math.max(-85, la[0] - pad), Math.min(85, la[1] + pad)]}};
  }

  function baseLayout(height) {
    return {margin: {l: 48, r: 16, t: 16, b: 40}, height: height, hovermode: "closest",
            legend: {orientation: "h", y: -0.15}, font: {family: "system-ui, sans-serif", size: 12}};
  }

  /** Draws the routes (or, before an answer, the locations) into `node`; empty when nothing has a place. */
  RW.drawRoutes = function (node, view) {
    if (!window.Plotly || view.coords === "none" || !view.locations.length) { node.hidden = true; return null; }
    node.hidden = false;
    var layout = baseLayout(node.clientWidth < 500 ? 340 : 440);
    if (geoMap(view)) {
      var streets = view.routes.some(function (r) { return r.road && r.road.length > 1; });
      var framed = view.locations.slice();  // by road, the frame holds the roads driven as well as the places
      view.routes.forEach(function (r) { (r.road || []).forEach(function (q) { framed.push({px: q[0], py: q[1]}); }); });
      layout.geo = Object.assign(bounds(framed, streets), {resolution: 50, showland: true, landcolor: "#f3f1ea",
                    showcountries: true, countrycolor: "#bbb", showsubunits: true, subunitcolor: "#ddd",
                    showlakes: true, lakecolor: "#dbe9f6",
                    showocean: true, oceancolor: "#e8f1fa", projection: {type: "mercator"},
                    showframe: false});
    } else {
      layout.xaxis = {title: {text: view.coords === "geo" ? "longitude" : "x"}, zeroline: false};
      layout.yaxis = {title: {text: view.coords === "geo" ? "latitude" : "y"}, zeroline: false,
                      scaleanchor: "x", scaleratio: 1};
    }
    return Plotly.react(node, routeTraces(view), layout, config());
  };

  /** The paper's before/after figure: the first feasible answer (`which` "first") or the final one ("final")
      drawn small into `node` from view.before_after; the caption (cost, generator) is the page's. */
  RW.drawAnswerAt = function (node, view, which) {
    var pair = view.before_after;
    if (!window.Plotly || !pair || view.coords === "none") { node.hidden = true; return null; }
    node.hidden = false;
    var shown = Object.assign({}, view, {routes: pair[which].routes, streets: which === "final" ? view.streets : []});
    var traces = routeTraces(shown);
    var layout = baseLayout(260);
    layout.showlegend = false;
    layout.margin = {l: 36, r: 8, t: 40, b: 28};
    layout.title = {text: (which === "first" ? "First feasible" : "Final") + " · cost " + RW.num(pair[which].cost),
                    font: {size: 13}};
    if (geoMap(view)) {
      layout.geo = Object.assign(bounds(view.locations, false), {resolution: 50, showland: true, landcolor: "#f3f1ea",
                    showcountries: true, countrycolor: "#bbb", projection: {type: "mercator"}, showframe: false});
    } else {
      var ys = view.locations.map(function (l) { return l.py; }).filter(function (y) { return y !== null; });
      var low = Math.min.apply(null, ys), high = Math.max.apply(null, ys), pad = 0.12 * (high - low || 1);
      layout.xaxis = {zeroline: false};
      // room above the top stop for its label, which a small figure would otherwise cut
      layout.yaxis = {zeroline: false, scaleanchor: "x", scaleratio: 1, range: [low - 1.6 * pad, high + pad]};
    }
    return Plotly.react(node, traces, layout, Object.assign(config(), {displayModeBar: false}));
  };

  var KINDS = {travel: {name: "Travel", color: "#4c78a8"}, waiting: {name: "Waiting", color: "#f2b701"},
               service: {name: "Service", color: "#2ca02c"}, "break": {name: "Break", color: "#9467bd"}};

  /** A time on the request's clock: whole numbers past 1,000 (VROOM's seconds), else 4 figures. */
  function clock(t) {
    return Math.abs(t) >= 1000 ? String(Math.round(t)) : RW.num(t, 4);
  }

  function loadText(load, dims) {
    if (!load || !dims) return null;
    return load.length === 1 ? RW.num(load[0]) : "[" + load.map(function (x) { return RW.num(x); }).join(", ") + "]";
  }

  /** What a stop's or a break's hover says: arrival, wait, service, the load after it. */
  function visitLines(step, dims) {
    var lines = ["arrives " + clock(step.arrival) + (step.waiting > 0 ? ", waits " + clock(step.waiting) : "")];
    lines.push((step.service > 0 ? "service " + clock(step.service) + " from " : "begins at ") + clock(step.begin));
    if (step.window) lines.push("window " + clock(step.window[0]) + "–" + clock(step.window[1]) +
                                (step.missed ? " (missed)" : ""));
    var load = loadText(step.load, dims);
    if (load !== null) lines.push("load after " + load);
    return lines;
  }

  function segmentHover(vehicle, s, dims) {
    var head = esc(vehicle.name) + " · ";
    var span = clock(s.start) + " → " + clock(s.end) + " (" + clock(s.end - s.start) + ")";
    if (s.kind === "travel") return head + "travel " + esc(s.place) + " → " + esc(s.to) + "<br>" + span;
    var steps = s.kind === "break" ? vehicle.pauses : vehicle.stops;
    var step = steps.filter(function (p) { return p.label === s.place; })[0];
    var what = s.kind === "waiting" ? "waiting for " : s.kind === "break" ? "break: " : "service at ";
    var lines = [head + what + esc(s.place), span];
    if (step && s.kind !== "waiting") lines = lines.concat(visitLines(step, dims));
    return lines.join("<br>");
  }

  /** A fleet run's day per vehicle (view.fleet, cut by the server from the verifier's timelines): one row per
      vehicle named as the request names it, travel, waiting, service and breaks as bars along the clock,
      a tick at every arrival. */
  RW.drawTimeline = function (node, view) {
    var fleet = view.fleet;
    if (!window.Plotly || !fleet || !fleet.vehicles.length) { node.hidden = true; return null; }
    node.hidden = false;
    var rows = fleet.vehicles.map(function (v) { return esc(v.name); });
    var traces = fleet.kinds.map(function (kind) {
      var x = [], base = [], y = [], text = [];
      fleet.vehicles.forEach(function (v, i) {
        v.segments.forEach(function (s) {
          if (s.kind !== kind) return;
          x.push(s.end - s.start); base.push(s.start); y.push(rows[i]); text.push(segmentHover(v, s, fleet.dims));
        });
      });
      return {type: "bar", orientation: "h", name: KINDS[kind].name, x: x, base: base, y: y, width: 0.6,
              hovertext: text, hoverinfo: "text", marker: {color: KINDS[kind].color, line: {width: 0}},
              meta: {kind: kind}};
    });
    var tx = [], ty = [], tt = [];  // the start of each row (also of an unused vehicle's) and every arrival
    fleet.vehicles.forEach(function (v, i) {
      tx.push(v.start); ty.push(rows[i]);
      tt.push(esc(v.name) + (v.used ? " leaves " + esc(v.depot) + " at " + clock(v.start) +
              "<br>done at " + clock(v.finish) + " (" + clock(v.duration) + ")" : ": not used"));
      v.stops.forEach(function (s) {
        tx.push(s.arrival); ty.push(rows[i]);
        tt.push([esc(v.name) + " · " + esc(s.label)].concat(visitLines(s, fleet.dims)).join("<br>"));
      });
    });
    traces.push({type: "scatter", mode: "markers", name: "Arrivals", x: tx, y: ty, hovertext: tt, hoverinfo: "text",
                 marker: {symbol: "line-ns-open", size: 16, color: "#111", line: {width: 1.5}},
                 meta: {arrivals: true}});
    var layout = baseLayout(90 + 46 * rows.length);
    layout.barmode = "overlay";
    layout.hovermode = "closest";
    layout.hoverlabel = {align: "left"};
    layout.margin = {l: 12, r: 16, t: 36, b: 40};
    layout.legend = {orientation: "h", x: 0, y: 1, yanchor: "bottom"};  // above: the same place for any fleet
    layout.xaxis = {title: {text: "time", standoff: 4}, zeroline: false};
    layout.yaxis = {type: "category", categoryorder: "array", categoryarray: rows, autorange: "reversed",
                    automargin: true};
    return Plotly.react(node, traces, layout, config());
  };

  /** Best feasible cost over time, each generator's own best in its colour, every candidate coloured by
      generator, infeasible ones crossed. */
  RW.drawHistory = function (node, view) {
    var h = view.history;
    if (!window.Plotly || (!h.candidates.length && !h.best.length)) { node.hidden = true; return null; }
    node.hidden = false;
    var traces = [];
    if (h.best.length) {
      traces.push({type: "scatter", mode: h.best.length > 1 ? "lines" : "lines+markers",
                   // wide and pale: each generator's own line is drawn over it where that generator led
                   line: {shape: "hv", color: h.generators && h.generators.length ? "rgba(17,17,17,0.3)" : "#111",
                          width: h.generators && h.generators.length ? 6 : 2}, marker: {color: "#111", size: 6},
                   name: "Best feasible", x: h.best.map(function (p) { return p.t; }),
                   y: h.best.map(function (p) { return p.cost; })});
    }
    var generators = (h.generators || []).map(function (own) { return own.generator; });
    h.candidates.forEach(function (c) { if (generators.indexOf(c.generator) < 0) generators.push(c.generator); });
    var type = h.candidates.length > 2000 && RW.webgl() ? "scattergl" : "scatter";
    // each generator's own best feasible cost over time, a line in its colour named by the generator
    (h.generators || []).forEach(function (own) {
      if (!own.points.length) return;
      var color = PALETTE[generators.indexOf(own.generator) % PALETTE.length];
      traces.push({type: "scatter", mode: "lines", legendgroup: own.generator, name: esc(own.generator),
                   line: {shape: "hv", color: color, width: 2}, hoverinfo: "text",
                   x: own.points.map(function (p) { return p.t; }), y: own.points.map(function (p) { return p.cost; }),
                   hovertext: own.points.map(function (p) {
                     return esc(own.generator) + ": its best " + RW.num(p.cost) + " at " + RW.num(p.t, 3) + " s";
                   }),
                   meta: {generator: own.generator, history: true}});
    });
    var drawn = {};
    (h.generators || []).forEach(function (own) { if (own.points.length) drawn[own.generator] = true; });
    generators.forEach(function (g, i) {
      [true, false].forEach(function (feasible) {
        var pts = h.candidates.filter(function (c) { return c.generator === g && c.feasible === feasible; });
        if (!pts.length) return;
        traces.push({type: type, mode: "markers", legendgroup: g, showlegend: !(feasible && drawn[g]),
                     name: esc(g) + (feasible ? "" : " (infeasible)"),
                     x: pts.map(function (c) { return c.t; }), y: pts.map(function (c) { return c.cost; }),
                     hovertext: pts.map(function (c) {
                       return "#" + c.seq + " " + esc(g) + " iteration " + c.iteration + "<br>cost " + RW.num(c.cost) +
                              (c.feasible ? "" : "<br>infeasible");
                     }),
                     hoverinfo: "text",
                     marker: {color: PALETTE[i % PALETTE.length], size: feasible ? 7 : 8,
                              symbol: feasible ? "circle" : "x-thin-open", opacity: feasible ? 0.8 : 0.6,
                              line: {width: 1.5, color: PALETTE[i % PALETTE.length]}}});
      });
    });
    if (h.final) {
      traces.push({type: "scatter", mode: "markers", name: "Answer · " + RW.num(h.final.cost),
                   x: [h.final.t], y: [h.final.cost],
                   marker: {color: "#f5b700", size: 18, symbol: "star", line: {color: "#111", width: 1}}});
    }
    var layout = baseLayout(node.clientWidth < 500 ? 300 : 320);
    layout.legend = {orientation: "h", y: -0.32};
    layout.margin.b = 56;
    layout.xaxis = {title: {text: "seconds", standoff: 4}, rangemode: "tozero"};
    layout.yaxis = {title: {text: "cost"}};
    return Plotly.react(node, traces, layout, config());
  };
})(window.RW);
