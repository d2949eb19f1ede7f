#version 120

uniform vec4 Globals[15];
attribute vec3 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec4 _202 = vec4(a_POSITION0, 1.0) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec4 _207 = _202 / vec4(_202.w);
    vec4 _223 = _207 * mat4(Globals[4], Globals[5], Globals[6], Globals[7]);
    vec2 _179 = Globals[14].xy * (vec2(1.0, 0.9921875) * _223.w) + _223.xy;
    vec4 _268 = _223;
    _268.x = _179.x;
    _268.y = _179.y;
    gl_Position = _268;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _207;
    v_TEXCOORD2 = normalize(Globals[9].xyz - _207.xyz);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

