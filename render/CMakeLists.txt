# render/: turns a Drawing into PNG, PDF, SVG, PS and EPS through Cairo; sees nothing but the Drawing.
# Its library, siv_render, arrives with the drawing-model issue; it may link siv_core's Drawing and Cairo,
# never OpenGL or the viewer.
