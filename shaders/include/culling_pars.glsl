// Per-piece light lists (lighteditor/gpu/culling.py): a table with, per piece, the offset
// and count of its point and spot lights in an index texture (and one for its lights with a size). Floor fragments find
// their piece from their position on a grid; objects are one piece per draw.
#if CULLED
uniform isampler2D u_table;   // RGBA32I: point offset, point count, spot offset, spot count
uniform isampler2D u_index;   // R32I: light indices, row-major, TEX_WIDTH wide
uniform int u_piece;          // >= 0: this draw is that piece; -1: the floor grid
uniform vec4 u_grid;          // origin-relative x and z of the grid corner, 1/cell size, cells
uniform int u_grid_base;      // piece index of the grid's first cell

// TEX_WIDTH is 1 << TEX_SHIFT: masks and shifts, as integer division is slow on CPU rasterisers
ivec2 tex_coord(int i) {
    return ivec2(i & (TEX_WIDTH - 1), i >> TEX_SHIFT);
}

int piece_at(vec3 P) {
    int piece = u_piece;
    if (piece < 0) {
        int n = int(u_grid.w);
        int ix = clamp(int(floor((P.x - u_grid.x) * u_grid.z)), 0, n - 1);
        int iz = clamp(int(floor((P.z - u_grid.y) * u_grid.z)), 0, n - 1);
        piece = u_grid_base + iz * n + ix;
    }
    return piece;
}

ivec4 piece_lists(vec3 P) {
    return texelFetch(u_table, tex_coord(piece_at(P)), 0);
}

#if AREA_CAP > 0
// The piece's lights with a size (their records' indices, sorted by shape, in u_index), in the
// table from texel u_area_base: offset, rect | disk << 16, sphere | tube << 16 counts, how many
uniform int u_area_base;
ivec4 piece_area_lists(vec3 P) {
    return texelFetch(u_table, tex_coord(u_area_base + piece_at(P)), 0);
}
#endif

int light_index(int i) {
    return texelFetch(u_index, tex_coord(i), 0).r;
}
#endif
