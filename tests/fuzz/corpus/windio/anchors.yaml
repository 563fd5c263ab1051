# Minimal synthetic windIO 1.x blade for the windIO reader tests: three
# airfoils (a circle, a thick and a thin NACA 4-digit section), 40 m span.
name: minimal test blade
components:
  blade:
    outer_shape_bem:
      airfoil_position:
        grid: [0.0, 0.3, 1.0]
        labels: [circle, thick, thin]
      chord:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [3, 3.6, 3, 2, 1]
      twist:
        grid: &g [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [0.2, 0.15, 0.05, 0, -0.03]
      pitch_axis:
        grid: *g
        values: [0.5, 0.4, 0.3, 0.3, 0.3]
      rthick:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [1.0, 0.4, 0.3, 0.2, 0.18]
      reference_axis:
        x:
          grid: [0.0, 0.25, 0.5, 0.75, 1.0]
          values: [0.0, -0.1, -0.3, -0.6, -1.0]
        y:
          grid: [0.0, 1.0]
          values: [0.0, 0.0]
        z:
          grid: [0.0, 0.25, 0.5, 0.75, 1.0]
          values: [0.0, 10.0, 20.0, 30.0, 40.0]
airfoils:
  - name: circle
    coordinates:
      x: [1, 0.93301, 0.75, 0.5, 0.25, 0.066987, 0, 0.066987, 0.25, 0.5, 0.75, 0.93301, 1]
      y: [0, 0.25, 0.43301, 0.5, 0.43301, 0.25, 0, -0.25, -0.43301, -0.5, -0.43301, -0.25, 0]
    relative_thickness: 1
  - name: thick
    coordinates:
      x: [1, 0.96194, 0.85355, 0.69134, 0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, 0.69134, 0.85355, 0.96194, 1]
      y: [0, 0.017996, 0.064795, 0.12396, 0.17621, 0.19996, 0.17694, 0.10527, 0, -0.10527, -0.17694, -0.19996, -0.17621, -0.12396, -0.064795, -0.017996, 0]
    relative_thickness: 0.4
  - name: thin
    coordinates:
      x: [1, 0.96194, 0.85355, 0.69134, 0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, 0.69134, 0.85355, 0.96194, 1]
      y: [0, 0.010555, 0.037729, 0.071067, 0.098737, 0.10894, 0.091588, 0.050995, 0, -0.043745, -0.06766, -0.071026, -0.059848, -0.040498, -0.020586, -0.0056413, 0]
    relative_thickness: 0.18
