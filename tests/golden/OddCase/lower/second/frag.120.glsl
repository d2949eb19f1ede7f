#version 120

uniform sampler2D DiffuseSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(DiffuseSampler, v_TEXCOORD0);
}

