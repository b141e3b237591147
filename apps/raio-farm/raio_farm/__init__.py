"""raio-farm: one frame's tiles (or a list of frames) rendered over a Dask cluster by
`raio render --crop`, and stitched into the image a single `raio render` would write."""
