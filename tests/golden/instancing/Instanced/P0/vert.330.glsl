#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 ViewProjection;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 9) in vec4 a_TEXCOORD1;
layout(location = 10) in vec4 a_TEXCOORD2;
layout(location = 11) in vec4 a_TEXCOORD3;
layout(location = 12) in vec4 a_TEXCOORD4;
out vec3 v_TEXCOORD3;
out vec3 v_TEXCOORD4;
out vec3 v_TEXCOORD5;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _231 = spvWorkaroundRowMajor(globals.ViewProjection) * (mat4(a_TEXCOORD1, a_TEXCOORD2, a_TEXCOORD3, a_TEXCOORD4) * a_POSITION0);
    vec2 _206 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _231.w) + _231.xy;
    vec4 _297 = _231;
    _297.x = _206.x;
    _297.y = _206.y;
    gl_Position = _297;
    v_TEXCOORD3 = a_TEXCOORD1.xyz;
    v_TEXCOORD4 = a_TEXCOORD2.xyz;
    v_TEXCOORD5 = a_TEXCOORD3.xyz;
    v_TEXCOORD0 = a_POSITION0.xy;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

