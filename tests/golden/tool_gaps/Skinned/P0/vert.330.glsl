#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 View;
    layout(row_major) mat4 Bones[4];
    vec4 LightColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 5) in vec4 a_BLENDINDICES0;
out vec3 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _182 = spvWorkaroundRowMajor(globals.Bones[int(a_BLENDINDICES0.x)]) * a_POSITION0;
    vec2 _164 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _182.w) + _182.xy;
    vec4 _241 = _182;
    _241.x = _164.x;
    _241.y = _164.y;
    gl_Position = _241;
    v_TEXCOORD0 = (vec3(globals.View[3].x, globals.View[3].y, globals.View[3].z) - ((-vec3(globals.View[3].x, globals.View[3].y, globals.View[3].z)) * 0.5)) + vec3(globals.View[0].z, globals.View[1].z, globals.View[2].z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

