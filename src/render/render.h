/*
 * render.h - the renderer (prefix vlr_): discrete volume ray tracing of a
 * prepared scene (API.md semantics 5-8, 10, 11) into its image file.
 */
#ifndef VLR_RENDER_H
#define VLR_RENDER_H

#include "model/scene.h"
#include "io/io.h"

/* Render scene s (vls_prepare done): its image when it has a camera and
 * an image, written atomically, then the distance maps of its objects'
 * vlRenderTexture requests (which need no camera).  Called on the user's
 * thread by the scene's vlEnd in every process (the image's and the
 * maps' rows are shared with vlParallel slaves; the parent writes the
 * files); runs the workers (user callbacks run on them and on the calling
 * thread).
 * Returns ERR_OK, ERR_PVM (a slave was lost; the files are complete),
 * ERR_FILEERROR (write failed; no partial file) or
 * ERR_INSUFFICIENTMEMORY, with a reason in why. */
vlenum vlr_render(const vls_scene *s, char why[VLI_WHY]);

/* The vlRenderTexture maps of scene s's objects, children included (each
 * one of vlr_render's shared jobs). */
int vlr_texture_count(const vls_scene *s);

#endif
