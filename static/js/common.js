/* Shared helpers. Every piece of user or model text goes into the page through textContent, never innerHTML. */
"use strict";
window.RW = window.RW || {};

(function (RW) {
  /** Build an element: el("p", {class: "x"}, ["text", child]). Strings become text nodes. */
  RW.el = function (tag, attrs, children) {
    var node = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (key) {
      var value = attrs[key];
      if (value === null || value === undefined || value === false) return;
      if (key === "text") node.textContent = String(value);
      else if (key === "class") node.className = value;
      else if (key.slice(0, 2) === "on") node.addEventListener(key.slice(2), value);
      else node.setAttribute(key, value === true ? "" : String(value));
    });
    (children || []).forEach(function (child) {
      if (child === null || child === undefined) return;
      node.appendChild(typeof child === "string" ? document.createTextNode(child) : child);
    });
    return node;
  };

  RW.clear = function (node) {
    while (node.firstChild) node.removeChild(node.firstChild);
    return node;
  };

  /** A cost or distance with up to 6 significant figures; a dash when absent. */
  RW.num = function (value, digits) {
    if (value === null || value === undefined || !isFinite(value)) return "—";
    return String(Number(Number(value).toPrecision(digits || 6)));
  };

  /** An error carrying the problem+json body the API answered with. */
  function ApiError(status, body) {
    this.status = status;
    this.body = body || {};
    this.message = (body && (body.detail || body.title)) || "The server answered " + status;
  }
  ApiError.prototype = Object.create(Error.prototype);
  RW.ApiError = ApiError;

  RW.json = function (url, options) {
    var init = Object.assign({headers: {"Accept": "application/json"}, credentials: "same-origin"}, options || {});
    if (init.body && typeof init.body !== "string") {
      init.body = JSON.stringify(init.body);
      init.headers = Object.assign({"Content-Type": "application/json"}, init.headers);
    }
    return fetch(url, init).then(function (response) {
      return response.text().then(function (text) {
        var body = null;
        try { body = text ? JSON.parse(text) : null; } catch (e) { body = {detail: text.slice(0, 300)}; }
        if (response.status === 401) {
          location.href = "/login?next=" + encodeURIComponent(location.pathname + location.search);
        }
        if (!response.ok) throw new ApiError(response.status, body);
        return body;
      });
    });
  };

  RW.TERMINAL = ["succeeded", "failed", "cancelled", "needs_input"];

  /**
   * Follow a run live: server-sent events first, polling the run document if the stream cannot be kept.
   * handlers: progress(data), change() (a new best or status: reload what is drawn), done(status).
   */
  RW.follow = function (runId, handlers) {
    var finished = false, source = null, timer = null, failures = 0, opened = false;
    function finish(status) {
      if (finished) return;
      finished = true;
      if (source) source.close();
      if (timer) clearTimeout(timer);
      handlers.done(status);
    }
    function poll() {
      RW.json("/api/v1/runs/" + encodeURIComponent(runId)).then(function (doc) {
        handlers.progress(doc.progress || {});
        handlers.change();
        if (RW.TERMINAL.indexOf(doc.status) >= 0) finish(doc.status);
        else timer = setTimeout(poll, 1000);
      }).catch(function () { timer = setTimeout(poll, 2000); });
    }
    function parse(event) {
      try { return JSON.parse(event.data); } catch (e) { return {}; }
    }
    if (!window.EventSource || RW.forcePolling) { poll(); return {stop: function () { finish(null); }}; }
    source = new EventSource("/api/v1/runs/" + encodeURIComponent(runId) + "/events");
    source.onopen = function () { opened = true; failures = 0; };
    source.addEventListener("progress", function (e) { handlers.progress(parse(e)); });
    source.addEventListener("best", function () { handlers.change(); });
    source.addEventListener("candidate", function () { handlers.candidate && handlers.candidate(); });
    source.addEventListener("status", function (e) { handlers.status && handlers.status(parse(e)); handlers.change(); });
    source.addEventListener("done", function (e) { finish(parse(e).status || null); });
    source.onerror = function () {
      failures += 1;
      if (finished) return;
      if (source.readyState === EventSource.CLOSED || failures >= 3 || !opened) {
        source.close();
        source = null;
        poll();
      }
    };
    return {stop: function () { finish(null); }};
  };

  /** Calls fn at most once per `ms`, the last call always landing. */
  RW.throttle = function (fn, ms) {
    var last = 0, pending = null;
    return function () {
      var wait = last + ms - Date.now();
      if (pending) return;
      if (wait <= 0) { last = Date.now(); fn(); return; }
      pending = setTimeout(function () { pending = null; last = Date.now(); fn(); }, wait);
    };
  };

  RW.statusText = function (status) { return String(status || "").replace(/_/g, " "); };
})(window.RW);
