# MAP-Elites over the rover's wheel speeds: where it ends after 2 s, and how cheaply.
plugins: [rover_plugin]
task: {type: rover, duration: 2.0}
container: {type: grid, shape: [40, 40]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 100
budget: {generations: 30}
