# Minimal synthetic windIO 2.x blade, the same blade as windio_minimal.yaml:
# twist in degrees, section_offset_y = pitch_axis * chord.
windIO_version: '2.0'
name: minimal test blade
components:
  blade:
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
    outer_shape:
      airfoils:
        - name: circle
          spanwise_position: 0.0
        - name: thick
          spanwise_position: 0.3
        - name: thin
          spanwise_position: 1.0
      chord:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [3, 3.6, 3, 2, 1]
      twist:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [11.459, 8.5944, 2.8648, 0, -1.7189]
      section_offset_y:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [1.5, 1.44, 0.9, 0.6, 0.3]
      rthick:
        grid: [0.0, 0.25, 0.5, 0.75, 1.0]
        values: [1.0, 0.4, 0.3, 0.2, 0.18]
airfoils:
  - name: circle
    coordinates:
      x: [1, 0.93301, 0.75, 0.5, 0.25, 0.066987, 0, 0.066987, 0.25, 0.5, 0.75, 0.93301, 1]
      y: [0, 0.25, 0.43301, 0.5, 0.43301, 0.25, 0, -0.25, -0.43301, -0.5, -0.43301, -0.25, 0]
    rthick: 1
  - name: thick
    coordinates:
      x: [1, 0.96194, 0.85355, 0.69134, 0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, 0.69134, 0.85355, 0.96194, 1]
      y: [0, 0.017996, 0.064795, 0.12396, 0.17621, 0.19996, 0.17694, 0.10527, 0, -0.10527, -0.17694, -0.19996, -0.17621, -0.12396, -0.064795, -0.017996, 0]
    rthick: 0.4
  - name: thin
    coordinates:
      x: [1, 0.96194, 0.85355, 0.69134, 0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, 0.69134, 0.85355, 0.96194, 1]
      y: [0, 0.010555, 0.037729, 0.071067, 0.098737, 0.10894, 0.091588, 0.050995, 0, -0.043745, -0.06766, -0.071026, -0.059848, -0.040498, -0.020586, -0.0056413, 0]
    rthick: 0.18
