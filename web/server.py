#!/usr/bin/env python3
"""Serve one folder on 127.0.0.1 (a secure context, as WebGPU needs) — web/serve.sh serves
dist/, the page as web/build.sh writes it.

Usage: server.py [PORT] [ROOT] (PORT 0: any free port). Prints the address once listening.
No caching, so a rebuild shows at once; .wasm served as application/wasm (needed for streaming
compilation). A file with a precompressed copy next to it (F.br, F.gz) is sent compressed when
the request's Accept-Encoding allows it (brotli first), with the type of F and
`Vary: Accept-Encoding`. No directory listings; nothing outside ROOT.
"""
import functools
import http.server
import os
import sys

# Encodings in order of preference, and the suffix of their precompressed files.
ENCODINGS = (("br", ".br"), ("gzip", ".gz"))


def accepted(header):
    """The content codings an Accept-Encoding header allows (q=0 excluded)."""
    out = set()
    for part in (header or "").split(","):
        token, _, params = part.strip().partition(";")
        q = 1.0
        for p in params.split(";"):
            name, _, value = p.strip().partition("=")
            if name == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        if token and q > 0:
            out.add(token.strip().lower())
    return out


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".css": "text/css",
        ".html": "text/html; charset=utf-8",
    }

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def list_directory(self, path):
        self.send_error(404, "File not found")
        return None

    def send_head(self):
        path = self.translate_path(self.path)
        if os.path.isdir(path):
            index = os.path.join(path, "index.html")
            if not self.path.split("?")[0].endswith("/") or not os.path.isfile(index):
                return super().send_head()  # redirect to "dir/", or 404
            path = index
        if not os.path.isfile(path) or path.endswith((".br", ".gz")):
            return super().send_head()
        allowed = accepted(self.headers.get("Accept-Encoding"))
        for coding, suffix in ENCODINGS:
            if coding in allowed and os.path.isfile(path + suffix):
                f = open(path + suffix, "rb")
                self.send_response(200)
                self.send_header("Content-Type", self.guess_type(path))
                self.send_header("Content-Encoding", coding)
                self.send_header("Vary", "Accept-Encoding")
                self.send_header("Content-Length", str(os.fstat(f.fileno()).st_size))
                self.end_headers()
                return f
        return super().send_head()

    def log_message(self, fmt, *args):
        if os.environ.get("ROTORPATH_SERVER_LOG"):
            super().log_message(fmt, *args)


def main():
    port = int(sys.argv[1]) if len(sys.argv) > 1 else 8080
    root = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "dist")
    if not os.path.isfile(os.path.join(root, "index.html")):
        sys.exit(f"server.py: {root} has no index.html (run web/build.sh first)")
    handler = functools.partial(Handler, directory=os.path.abspath(root))
    with http.server.ThreadingHTTPServer(("127.0.0.1", port), handler) as httpd:
        port = httpd.server_address[1]  # the one the OS chose when asked for port 0
        print(f"serving rotorpath on http://127.0.0.1:{port}/", flush=True)
        httpd.serve_forever()


if __name__ == "__main__":
    main()
