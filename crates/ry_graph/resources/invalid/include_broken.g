Include: <parts/broken.g>
