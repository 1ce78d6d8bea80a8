#!/usr/bin/env bash
# Rebuild chrepair/viewer/three-viewer.min.js: three.js with its glTF loader and
# orbit controls from the npm registry, bundled into one classic script (a page
# opened from disk, file://, cannot load ES modules). Needs Node.js and npm.
set -euo pipefail
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --silent "three@$THREE_VERSION" "esbuild@$ESBUILD_VERSION"
cat > entry.js <<'JS'
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
window.CHREPAIR_THREE = { THREE, GLTFLoader, OrbitControls };
JS
npx esbuild entry.js --bundle --minify --format=iife --legal-comments=inline --outfile="$repo/chrepair/viewer/three-viewer.min.js"
cp node_modules/three/LICENSE "$repo/chrepair/viewer/LICENSE-three.txt"
