#version 120

uniform vec4 Globals[7];
uniform sampler2D lantern_smooth;

varying vec3 v_NORMAL0;
varying vec4 v_TANGENT0;
varying vec3 v_BINORMAL0;
varying vec4 v_COLOR1;
vec3 Gains;

void main()
{
    Gains = Globals[4].xyz;
    gl_FragData[0] = (texture2D(lantern_smooth, floor(gl_FragCoord.xy) * vec2(0.015625)) * Gains[int(Globals[5].z)]) + (vec4((v_NORMAL0 + v_TANGENT0.xyz) + v_BINORMAL0, v_COLOR1.w) * (((gl_FrontFacing ? 1.0 : (-1.0)) > 0.0) ? 1.0 : 0.5));
}

