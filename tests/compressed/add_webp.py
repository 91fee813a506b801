#!/usr/bin/env python3
"""Gives a .gltf's textures EXT_texture_webp sources: for each image IMAGE.png, the WebP file
IMAGE.webp beside it (made by cwebp) becomes a new image that the textures prefer; the PNG
stays as the fallback `source` unless --required, which drops it and requires the extension.
  add_webp.py IN.gltf OUT.gltf [--required]"""
import json
import os
import sys

src, dst = sys.argv[1], sys.argv[2]
required = "--required" in sys.argv[3:]
doc = json.load(open(src))
images = doc["images"]
webp_of = {}
for i, img in enumerate(list(images)):
    uri = img.get("uri", "")
    if not uri.endswith(".png"):
        continue
    webp = uri[:-4] + ".webp"
    if not os.path.exists(os.path.join(os.path.dirname(dst), webp)):
        continue
    images.append({"uri": webp, "mimeType": "image/webp"})
    webp_of[i] = len(images) - 1
for t in doc.get("textures", []):
    if t.get("source") in webp_of:
        t.setdefault("extensions", {})["EXT_texture_webp"] = {"source": webp_of[t["source"]]}
        if required:
            del t["source"]
doc.setdefault("extensionsUsed", []).append("EXT_texture_webp")
if required:
    doc.setdefault("extensionsRequired", []).append("EXT_texture_webp")
json.dump(doc, open(dst, "w"), indent=1)
