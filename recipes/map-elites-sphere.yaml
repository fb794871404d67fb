# MAP-Elites on the 100-D sphere, the benchmark pyribs and QDax report:
# 100x100 grid, 540 evaluations per generation, iso+line variation.
seed: 0
task: {type: sphere, dim: 100}
container: {type: grid, shape: [100, 100]}
selector: {type: uniform}
variation:
  - {type: iso_line, iso_sigma: 0.01, line_sigma: 0.2}
batch_size: 540
budget: {generations: 1000}
outputs: {qd_offset: 0.0}
