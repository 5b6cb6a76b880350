# bad input: a triangle in two physical surfaces, each with its own section
mesh: {file: two_sections.geo, size: 0.25}
material: {E: 1, nu: 0.3, thickness: 0.01, steel: {E: 2e11, nu: 0.3}}
section:
  one: {thickness: 0.01, material: steel}
  two: {thickness: 0.02, material: steel}
bc: {clamped: edge}
load: {pressure: 1e-4}
