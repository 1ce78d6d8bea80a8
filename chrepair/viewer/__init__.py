"""Static files of the batch report's 3D viewer (three.js bundle, ``viewer.js``); rebuilt by ``scripts/build_viewer.sh``."""
