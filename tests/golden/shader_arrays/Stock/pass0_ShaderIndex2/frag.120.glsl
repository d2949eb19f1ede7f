#version 120

uniform vec4 Globals[15];
uniform sampler2D DiffuseSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(DiffuseSampler, v_TEXCOORD0) * Globals[4];
}

