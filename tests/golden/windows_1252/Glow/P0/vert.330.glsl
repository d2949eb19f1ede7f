#version 330

layout(std140) uniform Globals
{
    vec4 Glow;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 3) in vec4 a_COLOR0;
layout(location = 0) in vec4 a_POSITION0;
out vec4 v_COLOR0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _151 = spvWorkaroundRowMajor(globals.MatrixTransform) * a_POSITION0;
    vec2 _138 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _151.w) + _151.xy;
    vec4 _154 = _151;
    _154.x = _138.x;
    _154.y = _138.y;
    gl_Position = _154;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

