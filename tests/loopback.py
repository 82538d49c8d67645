"""The base URL in-process test clients use: a loopback name, which the app's Host check accepts (its default
name, testserver, is refused like any other site's name would be)."""

LOOPBACK = "http://127.0.0.1"
