#version 120
#extension GL_ARB_shader_texture_lod : enable

uniform vec4 Globals[14];
uniform sampler2D heightSampler;

attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec2 v_TEXCOORD2;

void main()
{
    vec4 _257 = a_POSITION0 + vec4((a_NORMAL0 * texture2DLod(heightSampler, a_TEXCOORD0, 0.0).x) * Globals[12].y, 0.0);
    vec4 _261 = _257 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _215 = Globals[13].xy * (vec2(1.0, 0.9921875) * _261.w) + _261.xy;
    vec4 _303 = _261;
    _303.x = _215.x;
    _303.y = _215.y;
    gl_Position = _303;
    v_TEXCOORD0 = _257.xyz;
    v_TEXCOORD1 = a_NORMAL0;
    v_TEXCOORD2 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

