/* The chat page: conversations, the composer (Enter sends, Shift+Enter breaks the line), attachments,
   examples, and one live run card per request. */
"use strict";

(function (RW) {
  var el = RW.el;
  var MAX_FILE_BYTES = 1900000; // the server takes request bodies up to 2 MB, and the text travels as JSON
  var root, messages, form, box, fileInput, attachment, limitInput, sendButton, list, welcome, modelRoutes;
  var state = {conversationId: null, file: null, busy: false};

  function scrollDown() { messages.scrollTop = messages.scrollHeight; }

  function bubble(role, text, extra) {
    var node = el("div", {class: "msg " + role}, [
      el("span", {class: "who", text: role === "user" ? "You" : "Routewright"}),
      el("p", {class: "text", text: text})
    ].concat(extra || []));
    messages.appendChild(node);
    scrollDown();
    return node;
  }

  function hideWelcome() { if (welcome) welcome.hidden = true; }

  function addCard(runId) {
    var card = new RW.RunCard(runId, function (view, already) {
      if (!already) { refreshList(); scrollDown(); }
    });
    var wrap = el("div", {class: "msg assistant run"}, [el("span", {class: "who", text: "Routewright"}), card.node]);
    messages.appendChild(wrap);
    card.start().then(scrollDown).catch(function (err) {
      card.node.appendChild(el("p", {class: "error", role: "alert", text: "Could not load this run: " + err.message}));
    });
    scrollDown();
    return card;
  }

  function setConversation(id, push) {
    state.conversationId = id || null;
    root.dataset.conversation = id || "";
    if (push) {
      var url = id ? "/?c=" + encodeURIComponent(id) : "/";
      if (location.pathname + location.search !== url) history.pushState({c: id}, "", url);
    }
    Array.prototype.forEach.call(list.querySelectorAll("a[data-conversation-id]"), function (a) {
      if (a.dataset.conversationId === id) a.setAttribute("aria-current", "true");
      else a.removeAttribute("aria-current");
    });
  }

  function refreshList() {
    return RW.json("/api/v1/conversations").then(function (page) {
      RW.clear(list);
      if (!page.items.length) list.appendChild(el("li", {class: "empty", text: "No conversations yet."}));
      page.items.forEach(function (c) {
        var link = el("a", {href: "/?c=" + encodeURIComponent(c.id), "data-conversation-id": c.id,
                            "aria-current": c.id === state.conversationId ? "true" : null}, [
          el("span", {class: "title", text: c.title}),
          el("span", {class: "meta"}, [el("span", {class: "status status-" + c.status, text: RW.statusText(c.status)}),
                                        " · " + new Date(c.updated_at).toLocaleString()])
        ]);
        list.appendChild(el("li", {}, [link]));
      });
    }).catch(function () { /* the list is a convenience; the conversation itself still works */ });
  }

  function openConversation(id) {
    return RW.json("/api/v1/conversations/" + encodeURIComponent(id)).then(function (conv) {
      Array.prototype.slice.call(messages.children).forEach(function (n) { if (n !== welcome) messages.removeChild(n); });
      hideWelcome();
      setConversation(conv.id, false);
      var carded = {};
      conv.messages.forEach(function (m) {
        if (m.role === "assistant" && m.run_id && carded[m.run_id]) return;
        if (m.role === "assistant" && m.run_id) { addCard(m.run_id); carded[m.run_id] = true; return; }
        bubble(m.role, m.text);
        if (m.run_id && !carded[m.run_id]) { addCard(m.run_id); carded[m.run_id] = true; }
      });
    }).catch(function (err) {
      bubble("assistant", "I could not open that conversation: " + err.message);
    });
  }

  function newConversation() {
    Array.prototype.slice.call(messages.children).forEach(function (n) { if (n !== welcome) messages.removeChild(n); });
    if (welcome) welcome.hidden = false;
    setConversation(null, true);
    box.focus();
  }

  function timeLimit() {
    var value = parseFloat(limitInput.value);
    return isFinite(value) && value > 0 ? Math.min(value, 3600) : parseFloat(root.dataset.timeLimit) || 10;
  }

  function setFile(file, text) {
    state.file = file ? {name: file.name, text: text} : null;
    RW.clear(attachment);
    if (!file) { fileInput.value = ""; return; }
    attachment.appendChild(el("span", {class: "chip"}, [
      el("span", {text: "Attached: " + file.name + " (" + Math.max(1, Math.round(file.size / 1024)) + " KB)"}),
      el("button", {type: "button", class: "chip-remove", "aria-label": "Remove the attached file " + file.name,
                    text: "×", onclick: function () { setFile(null); box.focus(); }})
    ]));
  }

  function submitRun(body, shownText, fileName) {
    hideWelcome();
    bubble("user", shownText, fileName ? [el("span", {class: "file-note", text: "📎 " + fileName})] : []);
    body.options = {time_limit_s: timeLimit()};
    // offered only when a model is configured (the server answers 422 naming the field otherwise)
    if (modelRoutes && modelRoutes.checked) body.options.generators = ["llm_population"];
    if (state.conversationId) body.conversation_id = state.conversationId;
    return RW.json("/api/v1/runs", {method: "POST", body: body}).then(function (doc) {
      if (doc.conversation_id && doc.conversation_id !== state.conversationId) {
        setConversation(doc.conversation_id, true);
      }
      addCard(doc.id);
      refreshList();
      return doc;
    });
  }

  function failed(err) {
    var detail = err && err.message ? err.message : String(err);
    bubble("assistant", "Sorry, I could not take that request: " + detail).classList.add("error");
  }

  function send() {
    if (state.busy) return;
    var text = box.value.trim(), file = state.file;
    if (!text && !file) { box.focus(); return; }
    state.busy = true;
    sendButton.disabled = true;
    var ready = Promise.resolve({message: text});
    if (file) {
      ready = RW.json("/api/v1/files/read", {method: "POST", body: {filename: file.name, text: file.text}})
        .then(function (reading) {
          if (reading.kind === "instance") return {instance: {format: reading.format, text: file.text}};
          if (text) return {message: text + "\n\n" + file.text};
          return {problem: reading.problem};
        });
    }
    ready.then(function (body) {
      var shown = text || (file ? "Plan routes for " + file.name : "");
      return submitRun(body, shown, file && file.name);
    }).then(function () {
      box.value = "";
      setFile(null);
    }).catch(failed).then(function () {
      state.busy = false;
      sendButton.disabled = false;
      box.focus();
    });
  }

  /** One click asks the example, in words, as if it had been typed. */
  function useExample(button) {
    setFile(null);
    box.value = button.dataset.request;
    send();
  }

  function init() {
    root = document.getElementById("chat");
    if (!root) return;
    messages = document.getElementById("messages");
    form = document.getElementById("composer");
    box = document.getElementById("message");
    fileInput = document.getElementById("file");
    attachment = document.getElementById("attachment");
    limitInput = document.getElementById("time-limit");
    modelRoutes = document.getElementById("model-routes");
    sendButton = document.getElementById("send");
    list = document.getElementById("conversation-list");
    welcome = document.getElementById("welcome");

    Array.prototype.forEach.call(document.querySelectorAll("button.example"), function (b) {
      RW.templateTitles[b.dataset.templateId] = b.querySelector("strong").textContent;
      b.addEventListener("click", function () { useExample(b); });
    });
    form.addEventListener("submit", function (e) { e.preventDefault(); send(); });
    box.addEventListener("keydown", function (e) {
      if (e.key === "Enter" && !e.shiftKey && !e.isComposing && !e.altKey && !e.ctrlKey && !e.metaKey) {
        e.preventDefault();
        send();
      }
    });
    fileInput.addEventListener("change", function () {
      var file = fileInput.files && fileInput.files[0];
      if (!file) return;
      if (file.size > MAX_FILE_BYTES) {
        failed(new Error(file.name + " is " + (file.size / 1048576).toFixed(1) + " MB; files up to " +
                         (MAX_FILE_BYTES / 1048576).toFixed(1) + " MB can be attached"));
        fileInput.value = "";
        return;
      }
      file.text().then(function (text) { setFile(file, text); })
        .catch(function () { failed(new Error("the file could not be read as text")); });
    });
    list.addEventListener("click", function (e) {
      var a = e.target.closest("a[data-conversation-id]");
      if (!a || e.ctrlKey || e.metaKey || e.shiftKey || e.button !== 0) return;
      e.preventDefault();
      setConversation(a.dataset.conversationId, true);
      openConversation(a.dataset.conversationId);
    });
    document.getElementById("new-conversation").addEventListener("click", function (e) {
      e.preventDefault();
      newConversation();
    });
    window.addEventListener("popstate", function () {
      var id = new URLSearchParams(location.search).get("c");
      if (id) openConversation(id); else newConversation();
    });
    if (root.dataset.conversation) openConversation(root.dataset.conversation);
    box.focus();
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
  else init();
})(window.RW);
