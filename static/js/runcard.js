/* One run as the chat shows it: how the request was read, live progress, the routes, the answer in words. */
"use strict";
window.RW = window.RW || {};

(function (RW) {
  var el = RW.el;
  RW.templateTitles = RW.templateTitles || {};

  function understood(view) {
    var s = view.summary, run = view.run, items = [];
    var title = run.template && (RW.templateTitles[run.template] || run.template);
    if (run.pathway === "matched" && title) items.push(el("li", {}, ["Matched the template “" + title + "”."]));
    else if (run.pathway === "formulated") {
      items.push(el("li", {}, ["Formulated from the constraint vocabulary" +
                               (title ? " (closest template: “" + title + "”)." : ".")]));
    }
    if (s) {
      items.push(el("li", {}, [s.locations + " locations: " + plural(s.stops, "stop") + " and " +
                               plural(s.depots.length, "depot") + " (" + s.depots.join(", ") + ")."]));
      s.routes.forEach(function (line) { items.push(el("li", {}, [line])); });
      items.push(el("li", {}, ["Distances: " + s.metric + ". Goal: " + s.objective + "."]));
      s.constraints.forEach(function (c) { items.push(el("li", {class: "constraint"}, [c.sentence])); });
    }
    if (!items.length) return null;
    return el("section", {class: "understood"}, [el("h3", {text: "How I read it"}), el("ul", {}, items)]);
  }

  function plural(n, word) { return n + " " + word + (n === 1 ? "" : "s"); }

  function proofText(best) {
    if (best.optimal) return "proven optimal";
    if (best.lower_bound !== null && best.lower_bound !== undefined && best.total_cost) {
      var gap = 100 * (best.total_cost - best.lower_bound) / Math.abs(best.total_cost);
      return "within " + RW.num(Math.max(0, gap), 3) + " % of the optimum (lower bound " + RW.num(best.lower_bound) + ")";
    }
    return "not proven optimal";
  }

  function checklist(view) {
    var best = view.run.best, s = view.summary;
    if (!best) return null;
    var byKind = {};
    best.violations.forEach(function (v) { (byKind[v.kind] = byKind[v.kind] || []).push(v.message); });
    var items = [], named = {};
    (s ? s.constraints : []).forEach(function (c) { named[c.kind] = true; });
    var structural = best.violations.filter(function (v) { return !named[v.kind]; });
    var rules = (s ? s.routes.concat(s.rules) : []).map(function (r) { return {kind: null, sentence: r}; });
    rules.concat(s ? s.constraints : []).forEach(function (c) {
      var broken = c.kind ? byKind[c.kind] : (structural.length ? [] : null);
      items.push(el("li", {class: broken ? "bad" : "ok"}, [
        el("span", {class: "tick", "aria-hidden": "true", text: broken ? "✗" : "✓"}),
        el("span", {class: "visually-hidden", text: broken ? "Violated: " : "Verified: "}),
        c.sentence,
        broken ? el("ul", {}, broken.map(function (m) { return el("li", {text: m}); })) : null
      ]));
    });
    Object.keys(byKind).forEach(function (kind) {
      if (named[kind]) return;
      byKind[kind].forEach(function (m) {
        items.push(el("li", {class: "bad"}, [el("span", {class: "tick", "aria-hidden": "true", text: "✗"}), m]));
      });
    });
    return el("ul", {class: "checklist", "aria-label": "Constraints checked by the verifier"}, items);
  }

  function answer(view) {
    var run = view.run, best = run.best, parts = [];
    if (run.question) parts.push(el("p", {class: "question", text: run.question}));
    if (run.error) parts.push(el("p", {class: "error", role: "alert", text: run.error}));
    if (best) {
      parts.push(el("ul", {class: "route-list"}, best.routes.map(function (r, i) {
        var vehicle = view.routes[i] && view.routes[i].vehicle;  // a fleet's route is its vehicle's, by name
        return el("li", {}, [el("strong", {text: "Route " + (i + 1)}),
                             vehicle ? " · " : null, vehicle ? el("span", {class: "vehicle-name", text: vehicle}) : null,
                             " (" + RW.num(r.cost) + "): " + r.stops.join(" → ")]);
      })));
      parts.push(el("p", {class: "total"}, [
        "Total ", el("strong", {text: RW.num(best.total_cost)}), " · ",
        el("span", {class: best.feasible ? "ok" : "bad",
                    text: best.feasible ? "verified feasible" : best.violations.length + " violations"}),
        " · " + proofText(best)
      ]));
      if (best.unassigned && best.unassigned.length) {
        parts.push(el("p", {}, ["Left out: " + best.unassigned.map(function (u) {
          return u.stop + " (" + u.reason + ")"; }).join(", ")]));
      }
      parts.push(checklist(view));
    }
    var notes = replyNotes(view.reply, !!best);
    if (notes && !run.question) parts.unshift(el("p", {class: "reply", text: notes}));
    return parts.length ? el("div", {class: "answer"}, parts) : null;
  }

  /** The reply without the route and total lines the card already shows: what was assumed or changed. */
  function replyNotes(reply, hasRoutes) {
    if (!reply) return "";
    if (!hasRoutes) return reply;
    return reply.split("\n").filter(function (line) {
      return !/^Route \d+: /.test(line) && !/^Total [^;]*;/.test(line);
    }).join("\n").trim();
  }

  function progressText(p, status) {
    var bits = [plural(p.candidates || 0, "candidate")];
    if (p.best_cost !== null && p.best_cost !== undefined) bits.push("best " + RW.num(p.best_cost));
    bits.push(RW.num(p.elapsed_s || 0, 3) + " s" + (p.time_limit_s ? " of " + RW.num(p.time_limit_s, 4) + " s" : ""));
    return (status === "queued" ? "Queued · " : "") + bits.join(" · ");
  }

  /** A card that follows run `runId` until it ends; `onDone(view)` is called once it has. */
  RW.RunCard = function (runId, onDone) {
    var self = this;
    this.id = runId;
    this.view = null;
    this.progress = {};
    this.status = "queued";
    this.node = el("article", {class: "run-card", "data-run-id": runId, "aria-label": "Run " + runId.slice(0, 8)});
    this.readNode = el("div", {class: "read"});
    this.bar = el("progress", {max: "1", value: "0", "aria-label": "Search progress against the time limit"});
    this.barText = el("span", {class: "progress-text", "aria-live": "off"});
    this.stopButton = el("button", {type: "button", class: "button secondary small stop", text: "Stop",
                                    "aria-label": "Stop this run and keep the best answer so far",
                                    onclick: function () { self.cancel(); }});
    this.live = el("div", {class: "live", hidden: true}, [this.bar, this.barText, this.stopButton]);
    this.routesNode = el("div", {class: "figure routes-figure", role: "img", "aria-label": "Map of the routes"});
    this.answerNode = el("div", {class: "answer-slot"});
    this.historyNode = el("div", {class: "figure history-figure", role: "img",
                                  "aria-label": "Cost of every candidate over time"});
    this.historyBox = el("details", {class: "history", hidden: true}, [el("summary", {text: "Cost over the search"}),
                                                                     this.historyNode]);
    this.historyBox.addEventListener("toggle", function () { if (self.view) RW.drawHistory(self.historyNode, self.view); });
    this.daysNode = el("div", {class: "figure timeline-figure", role: "img",
                               "aria-label": "Each vehicle's day: travel, waiting, service and breaks"});
    this.daysBox = el("details", {class: "history days", hidden: true, open: true},
                      [el("summary", {text: "Each vehicle's day"}), this.daysNode]);
    this.daysBox.addEventListener("toggle", function () { if (self.view) RW.drawTimeline(self.daysNode, self.view); });
    this.link = el("a", {href: "/runs/" + encodeURIComponent(runId), class: "details-link",
                         text: "Details, every candidate and downloads"});
    [this.readNode, this.live, this.routesNode, this.answerNode, this.daysBox, this.historyBox, this.link]
      .forEach(function (n) { self.node.appendChild(n); });
    this.refresh = RW.throttle(function () { self.load(); }, 1200);
    this.onDone = onDone || function () {};
  };

  RW.RunCard.prototype.load = function () {
    var self = this;
    return RW.json("/runs/" + encodeURIComponent(this.id) + "/view.json").then(function (view) {
      return Promise.resolve(self.render(view)).then(function () { return view; }, function () { return view; });
    });
  };

  RW.RunCard.prototype.render = function (view) {
    this.view = view;
    this.status = view.run.status;
    this.node.dataset.status = view.run.status;
    this.progress = Object.assign({}, this.progress, view.run.progress);
    RW.clear(this.readNode);
    var read = understood(view);
    if (read) this.readNode.appendChild(read);
    this.showProgress();
    var drawn = RW.drawRoutes(this.routesNode, view);
    RW.clear(this.answerNode);
    var words = answer(view);
    if (words) this.answerNode.appendChild(words);
    this.daysBox.hidden = !(view.fleet && view.fleet.answered);  // a fleet run, once it has an answer
    if (!this.daysBox.hidden && this.daysBox.open) RW.drawTimeline(this.daysNode, view);
    this.historyBox.hidden = !(view.history.candidates.length || view.history.best.length);
    if (this.historyBox.open) RW.drawHistory(this.historyNode, view);
    return drawn || Promise.resolve();
  };

  RW.RunCard.prototype.cancel = function () {
    var self = this;
    this.stopButton.disabled = true;
    RW.json("/api/v1/runs/" + encodeURIComponent(this.id), {method: "DELETE"}).then(function () { self.refresh(); })
      .catch(function () { self.stopButton.disabled = false; });
  };

  RW.RunCard.prototype.showProgress = function () {
    var running = RW.TERMINAL.indexOf(this.status) < 0;
    this.stopButton.hidden = !running;
    var p = this.progress, limit = p.time_limit_s || 0;
    var elapsed = (p.elapsed_s || 0) + (running && this.status === "running" && this.stamp ?
                                         (Date.now() - this.stamp) / 1000 : 0);
    if (limit) elapsed = Math.min(elapsed, limit);
    this.live.hidden = !running && !p.candidates;
    this.live.classList.toggle("finished", !running);
    this.bar.max = limit || 1;
    this.bar.value = running ? elapsed : (limit || 1);
    this.barText.textContent = progressText(Object.assign({}, p, {elapsed_s: running ? elapsed : p.elapsed_s}),
                                            this.status);
  };

  /** Load the run, then stream its progress until it ends. */
  RW.RunCard.prototype.start = function () {
    var self = this;
    return this.load().then(function (view) {
      if (RW.TERMINAL.indexOf(view.run.status) >= 0) { self.onDone(view, true); return; }
      self.stamp = Date.now();
      self.ticker = setInterval(function () { self.showProgress(); }, 250);
      self.follower = RW.follow(self.id, {
        progress: function (data) {
          ["candidates", "best_cost", "elapsed_s", "time_limit_s"].forEach(function (k) {
            if (data[k] !== undefined) self.progress[k] = data[k];
          });
          if (data.elapsed_s !== undefined) self.stamp = Date.now();
          if (self.status === "queued") self.status = "running";
          self.showProgress();
        },
        status: function (data) { if (data.status) self.status = data.status; },
        change: function () { self.refresh(); },
        done: function () {
          clearInterval(self.ticker);
          self.load().then(function (v) { self.onDone(v); });
        }
      });
    });
  };
})(window.RW);
