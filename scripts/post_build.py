#!/usr/bin/env python3
"""Trunk post-build hook.

1. Moves Trunk's inline bootstrap <script> into boot.js, so the page runs under
   a Content-Security-Policy without 'unsafe-inline'.
2. Stamps the service worker with a build id (a hash of the built files), so a
   new deployment gets a new cache and the page can offer the update.
"""
import hashlib
import os
import re
import sys

staging = os.environ.get("TRUNK_STAGING_DIR") or (sys.argv[1] if len(sys.argv) > 1 else "dist")
index_path = os.path.join(staging, "index.html")
with open(index_path, encoding="utf-8") as f:
    html = f.read()

pattern = re.compile(r"<script(?P<attrs>[^>]*)>(?P<body>.*?)</script>", re.S)
boot = []


def extract(match):
    attrs, body = match.group("attrs"), match.group("body")
    if "src=" in attrs or not body.strip():
        return match.group(0)
    boot.append(body.strip())
    return ""


html = pattern.sub(extract, html)
if boot:
    with open(os.path.join(staging, "boot.js"), "w", encoding="utf-8") as f:
        f.write("\n".join(boot) + "\n")
    html = html.replace("</head>", '<script type="module" src="./boot.js"></script>\n</head>', 1)
# Integrity attributes would pin files the hook may not know about; drop them
# (the CSP already restricts scripts to this origin).
html = re.sub(r'\s(integrity|nonce)="[^"]*"', "", html)
with open(index_path, "w", encoding="utf-8") as f:
    f.write(html)

digest = hashlib.sha256()
for name in sorted(os.listdir(staging)):
    path = os.path.join(staging, name)
    if os.path.isfile(path) and name != "sw.js":
        with open(path, "rb") as f:
            digest.update(name.encode())
            digest.update(f.read())
sw_path = os.path.join(staging, "sw.js")
with open(sw_path, encoding="utf-8") as f:
    sw = f.read()
with open(sw_path, "w", encoding="utf-8") as f:
    f.write(sw.replace("__BUILD_ID__", digest.hexdigest()[:16]))
print(f"post_build: boot.js ({len(boot)} inline script(s) moved), sw build {digest.hexdigest()[:16]}")
