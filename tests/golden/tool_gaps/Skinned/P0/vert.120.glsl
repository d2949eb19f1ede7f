#version 120

uniform vec4 Globals[22];
attribute vec4 a_POSITION0;
attribute vec4 a_BLENDINDICES0;
varying vec3 v_TEXCOORD0;

void main()
{
    vec4 _182 = a_POSITION0 * mat4(Globals[int(a_BLENDINDICES0.x) * 4 + 4], Globals[int(a_BLENDINDICES0.x) * 4 + 5], Globals[int(a_BLENDINDICES0.x) * 4 + 6], Globals[int(a_BLENDINDICES0.x) * 4 + 7]);
    vec2 _164 = Globals[21].xy * (vec2(1.0, 0.9921875) * _182.w) + _182.xy;
    vec4 _241 = _182;
    _241.x = _164.x;
    _241.y = _164.y;
    gl_Position = _241;
    v_TEXCOORD0 = (vec3(Globals[0].w, Globals[1].w, Globals[2].w) - ((-vec3(Globals[0].w, Globals[1].w, Globals[2].w)) * 0.5)) + vec3(Globals[2].x, Globals[2].y, Globals[2].z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

