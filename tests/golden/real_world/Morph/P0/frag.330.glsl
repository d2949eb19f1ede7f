#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec3 lantern_Gains;
    vec2 Center;
    float Channel;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D lantern_smooth;

in vec3 v_NORMAL0;
in vec4 v_TANGENT0;
in vec3 v_BINORMAL0;
in vec4 v_COLOR1;
layout(location = 0) out vec4 o_COLOR0;
vec3 Gains;

void main()
{
    Gains = globals.lantern_Gains;
    o_COLOR0 = (texture(lantern_smooth, floor(gl_FragCoord.xy) * vec2(0.015625)) * Gains[int(globals.Channel)]) + (vec4((v_NORMAL0 + v_TANGENT0.xyz) + v_BINORMAL0, v_COLOR1.w) * (((gl_FrontFacing ? 1.0 : (-1.0)) > 0.0) ? 1.0 : 0.5));
}

