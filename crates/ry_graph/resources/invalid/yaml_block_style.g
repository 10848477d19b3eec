Include: <parts/block.yml>
