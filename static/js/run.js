/* The run page: draws its figures from the run's view and, while the run is live, follows it. */
"use strict";

(function (RW) {
  function init() {
    var page = document.getElementById("run-page");
    if (!page) return;
    var id = page.dataset.runId;
    var routes = document.getElementById("routes-figure");
    var history = document.getElementById("history-figure");
    var timeline = document.getElementById("timeline-figure");  // fleet runs only
    var bar = document.getElementById("run-progress-bar");
    var text = document.getElementById("run-progress-text");
    function draw() {
      return RW.json("/runs/" + encodeURIComponent(id) + "/view.json").then(function (view) {
        RW.drawRoutes(routes, view);
        RW.drawHistory(history, view);
        if (timeline) RW.drawTimeline(timeline, view);
        drawBeforeAfter(view);
        return view;
      });
    }
    var pair = document.getElementById("before-after");
    /** The first feasible answer beside the final one, for a run whose answer improved on its first. */
    function drawBeforeAfter(view) {
      var ba = view.before_after;
      pair.hidden = !ba;
      if (!ba) return;
      var first = ba.first, final = ba.final;
      document.getElementById("first-caption").textContent = "First feasible answer: cost " + RW.num(first.cost) +
        ", by " + first.generator + " at " + RW.num(first.t, 3) + " s";
      document.getElementById("final-caption").textContent = "Final answer: cost " + RW.num(final.cost) +
        (final.generator ? ", by " + final.generator : "") +
        (ba.reduction_pct !== null ? " (" + RW.num(ba.reduction_pct, 3) + " % cheaper)" : "");
      ["first", "final"].forEach(function (which) {  // the routes in words too, where they are short
        var list = document.getElementById(which + "-routes");
        RW.clear(list);
        if (view.locations.length > 25) return;
        ba[which].routes.forEach(function (r) {
          list.appendChild(RW.el("li", {text: "Route " + r.number + ": " +
                                               r.points.map(function (p) { return p.label; }).join(" → ")}));
        });
      });
      RW.drawAnswerAt(document.getElementById("first-figure"), view, "first");
      RW.drawAnswerAt(document.getElementById("final-figure"), view, "final");
    }
    var redraw = RW.throttle(draw, 1500);
    draw().then(function (view) {
      if (RW.TERMINAL.indexOf(view.run.status) >= 0) return;
      RW.follow(id, {
        progress: function (p) {
          if (p.elapsed_s !== undefined) bar.value = p.elapsed_s;
          var bits = [];
          if (p.candidates !== undefined) bits.push(p.candidates + " candidates");
          if (p.best_cost !== undefined && p.best_cost !== null) bits.push("best " + RW.num(p.best_cost));
          text.textContent = bits.join(" · ");
        },
        change: redraw,
        done: function () { location.reload(); }
      });
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
  else init();
})(window.RW);
