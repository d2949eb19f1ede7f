#version 100

uniform vec4 Globals[21];
attribute vec4 a_POSITION0;
attribute vec4 a_BLENDINDICES0;
varying vec3 v_TEXCOORD0;

void main()
{
    gl_Position = a_POSITION0 * mat4(Globals[int(a_BLENDINDICES0.x) * 4 + 4], Globals[int(a_BLENDINDICES0.x) * 4 + 5], Globals[int(a_BLENDINDICES0.x) * 4 + 6], Globals[int(a_BLENDINDICES0.x) * 4 + 7]);
    v_TEXCOORD0 = (vec3(Globals[0].w, Globals[1].w, Globals[2].w) - ((-vec3(Globals[0].w, Globals[1].w, Globals[2].w)) * 0.5)) + vec3(Globals[2].x, Globals[2].y, Globals[2].z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

