/* The run page: draws both figures from the run's view and, while the run is live, follows it. */
"use strict";

(function (RW) {
  function init() {
    var page = document.getElementById("run-page");
    if (!page) return;
    var id = page.dataset.runId;
    var routes = document.getElementById("routes-figure");
    var history = document.getElementById("history-figure");
    var bar = document.getElementById("run-progress-bar");
    var text = document.getElementById("run-progress-text");
    function draw() {
      return RW.json("/runs/" + encodeURIComponent(id) + "/view.json").then(function (view) {
        RW.drawRoutes(routes, view);
        RW.drawHistory(history, view);
        return view;
      });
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
