a: {}
Include: <parts/does_not_exist.g>
