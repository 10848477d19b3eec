Include: <parts/stray.yml>
